#pragma once
// The files of one run, replaced in an output folder as one transaction.
//
//   io::OutputTransaction out(folder);                 // touches nothing yet
//   out.add("results.json", json_text);                // staged, not yet visible
//   out.add("frames/frame_0000.png", png_bytes);       // subfolders are made as needed
//   out.add_file("animation.mp4", encoder_output);     // a file written elsewhere, moved in (large outputs)
//   out.commit();                                      // every file in place, or none (OutputError)
//
// Guarantees, for every file the transaction names:
// - the commit is one step to any reader (issue 21): at every instant the folder's path names a folder that
//   holds either every earlier file or every new one, never some of each, also when the process is killed
//   at any point of the commit (where the exchange below is possible; else see the fallback);
// - after a failure (an exception from add() or commit(), or the transaction destroyed uncommitted) every
//   file of the folder is as it was, and neither the staging folder nor a folder that the transaction made
//   (the output folder, its parents, subfolders like frames/) is left behind;
// - after concurrent runs into one folder, every file named by both comes from the same run (the last to
//   commit): commits hold an exclusive flock(2) on the output folder itself;
// - files of the folder that the transaction does not name stay (what other commands or the user put there).
//
// How: each file is written into a staging folder, <folder>/.equibal-staging-<random>/, on the folder's file
// system. commit() takes the folder's lock, hard-links each file it replaces into the staging folder (which
// fails for a file that cannot be replaced, e.g. an immutable one, before anything changed), and then:
// - exchanges the folder with its next generation: the staged files, with every entry of the folder that the
//   commit neither replaces nor removes (files hard-linked, folders moved, the folder's mode and group),
//   moved beside the folder as <parent>/.equibal-next-<random> and swapped with it by one
//   renameat2(RENAME_EXCHANGE); the earlier generation is then removed. The folder stays a real folder at
//   the same path, with its files directly inside; it is another folder (inode) after each commit, so a
//   process working inside it (a shell's cwd) sees the earlier one until it enters it again, and the lock
//   is retaken on the folder that the path names. A file another process put into the folder during the
//   commit is moved into the new generation after the exchange.
// - the fallback, where that is not possible (no RENAME_EXCHANGE on this file system or kernel, a parent
//   folder that this user cannot write, the folder "/", a mount point, a folder of another user or one
//   with extended attributes or ACLs, a file in it that cannot be hard-linked, or this process working
//   inside it): writes a journal, renames the staged files into place one by one (each rename atomic, the
//   set not: a reader may see old and new files together meanwhile) and removes the journal; on a failure
//   it renames the old files back.
// SIGINT, SIGTERM, SIGHUP and SIGQUIT wait while commit() runs. A run killed anyway leaves a staging folder
// that no process holds a lock on: the next transaction in that folder rolls back its half-done commit, if
// any, from the journal and removes it (and the temporaries .<name>.<16 hex>.tmp that equibal 0.1 left when
// interrupted). For the exchange, that is: a folder moved into the next generation is moved back, and the
// generation beside the folder (the unfinished next one, or the earlier one after the exchange) is removed;
// a kill in the few system calls between moving a folder of the user's into the next generation and the
// exchange leaves that folder there until the next run in the folder puts it back.
//
// The folder's own files are data, not instructions (issue 14): anyone who can write into an output folder
// can plant a staging folder there, so recovery accepts only what this program writes (a staging folder of
// a generated name, a real folder of this user, a journal with this version's header whose entries are
// plain relative names, each entry undone only where the folder holds the very file, by inode, that the
// commit put there), never follows a symlink, and leaves anything else alone with a warning (io::warn).
// Nothing outside the output folder is ever removed or replaced, but for the generation beside it that
// the commit made (a real folder of this user, of the generated name and the inode its journal recorded).
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace equibal::io {

class OutputTransaction {
public:
    explicit OutputTransaction(std::filesystem::path folder);
    ~OutputTransaction();  // not committed: everything staged and every folder made for it is removed
    OutputTransaction(const OutputTransaction&) = delete;
    OutputTransaction& operator=(const OutputTransaction&) = delete;

    // Stages `content` as `name`, a relative path of plain components ("results.json",
    // "frames/frame_0000.png"); each name once. OutputError if it cannot be written.
    void add(std::string_view name, std::string_view content);
    // Stages a file already written at `written` by moving it (renamed when on the folder's file system,
    // else copied and removed). A large output can be written straight into scratch_folder() for that.
    void add_file(std::string_view name, const std::filesystem::path& written);
    // A folder inside the staging folder where large outputs can be written before add_file(); it goes
    // with the staging folder.
    std::filesystem::path scratch_folder();

    // At commit, under the folder's lock, removes every regular file of `subfolder` (a plain name, e.g.
    // "frames") whose file name `is_ours` accepts and that this transaction does not write: the frames of an
    // earlier, longer animation. Inside the commit, so that concurrent runs never leave a mix, and rolled
    // back like the rest.
    void remove_stale(std::string_view subfolder, std::function<bool(std::string_view file_name)> is_ours);

    // Puts every staged file in place (OutputError, and nothing changed, if that is not possible).
    void commit();
    // The stale files the commit removed (names relative to the folder).
    const std::vector<std::string>& removed() const { return removed_; }

    const std::filesystem::path& folder() const { return folder_; }
    const std::vector<std::string>& names() const { return names_; }

private:
    struct Staging;
    void ensure_staging();
    void remove_staging();

    std::filesystem::path folder_;
    std::vector<std::string> names_;
    struct Stale {
        std::string subfolder;
        std::function<bool(std::string_view)> is_ours;
    };
    std::vector<Stale> stale_;
    std::vector<std::string> removed_;
    std::unique_ptr<Staging> staging_;
    bool committed_ = false;
};

}  // namespace equibal::io
