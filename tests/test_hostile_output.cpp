// Issue 14, the output folder's own files are data, not instructions: a staging folder planted in an output
// folder (by anyone who can write there) never makes a run remove or replace a file outside it, and the
// stale frames of a longer animation go in the same locked commit as the new ones.
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "io/messages.hpp"
#include "io/output_transaction.hpp"
#include "io/results.hpp"
#include "render/animation/animation.hpp"
#include "report_support.hpp"

using Catch::Matchers::Contains;
namespace fs = std::filesystem;

namespace {

// The shared helpers (report_support.hpp) under the names this file uses.
std::string read_text(const fs::path& path) { return equibal::test::read_bytes(path); }
void write_text(const fs::path& path, const std::string& text) { equibal::test::write_bytes(path, text); }

unsigned long long inode(const fs::path& path) {
    struct stat s {};
    REQUIRE(::lstat(path.c_str(), &s) == 0);
    return static_cast<unsigned long long>(s.st_ino);
}

struct Run {
    int exit_code;
    std::string out, err;
};

class Box {
public:
    Box() {
        std::random_device device;
        root_ = fs::temp_directory_path() / fmt::format("equibal-test-hostile-{:08x}{:08x}", device(), device());
        fs::create_directories(root_ / "work");
    }
    ~Box() {
        std::error_code ignored;
        fs::remove_all(root_, ignored);
    }
    Box(const Box&) = delete;
    Box& operator=(const Box&) = delete;
    fs::path path(const std::string& relative) const { return root_ / "work" / relative; }
    Run run(const std::string& arguments) const {
        const fs::path out = root_ / "stdout.txt", err = root_ / "stderr.txt";
        const int status = std::system(fmt::format("cd '{}' && '{}' {} < /dev/null > '{}' 2> '{}'",
                                                   path("").string(), EQUIBAL_EXECUTABLE, arguments, out.string(),
                                                   err.string())
                                           .c_str());
        return {WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status, read_text(out), read_text(err)};
    }

private:
    fs::path root_;
};

// Collects io::warn's lines while it lives.
class Warnings {
public:
    Warnings() {
        equibal::io::set_warning_sink([this](const std::string& line) { lines.push_back(line); });
    }
    ~Warnings() { equibal::io::set_warning_sink({}); }
    std::vector<std::string> lines;
};

}  // namespace

TEST_CASE("a planted journal naming ../victim.txt leaves the file outside the folder alone", "[robust][output][hostile]") {
    const Box box;
    write_text(box.path("victim.txt"), "the user's file\n");
    // The repro: an old-style journal naming a file outside the folder (deleted before issue 14).
    const fs::path planted = box.path("F/.equibal-staging-0000000000000000");
    fs::create_directories(planted);
    write_text(planted / "journal", "../victim.txt\n");
    const Run first = box.run("solve --states 9 --out F");
    CHECK(first.exit_code == 0);
    CHECK(read_text(box.path("victim.txt")) == "the user's file\n");
    CHECK_THAT(first.err, Contains("equibal: warning: left") && Contains(".equibal-staging-0000000000000000"));
    CHECK(fs::exists(box.path("F/results.json")));
    CHECK(fs::exists(planted / "journal"));  // not ours: left for the user to look at

    // The same with this version's header and a planted previous/ file (it overwrote victim.txt before).
    fs::remove_all(planted);
    fs::create_directories(planted / "previous");
    write_text(planted / "victim.txt", "planted content\n");  // previous/../victim.txt
    write_text(planted / "journal", "equibal journal 2\nR 0 1 ../victim.txt\n");
    const std::string results = read_text(box.path("F/results.json"));
    const Run second = box.run("solve --states 9 --out F");
    CHECK(second.exit_code == 0);
    CHECK(read_text(box.path("victim.txt")) == "the user's file\n");
    CHECK_THAT(second.err, Contains("\\\"../victim.txt\\\"") || Contains("../victim.txt"));
}

TEST_CASE("a planted journal is followed neither through a symlinked staging folder nor a symlinked subfolder",
          "[robust][output][hostile]") {
    const Box box;
    const fs::path folder = box.path("F");
    fs::create_directories(folder);
    write_text(folder / "notes.txt", "the user's notes\n");
    // A staging folder that is a symlink to a folder outside, holding a journal that is right in every other
    // respect: it names a file of the folder by its true inode (a roll-back would remove it).
    fs::create_directories(box.path("outside"));
    write_text(box.path("outside/journal"), fmt::format("equibal journal 2\nR {} 0 notes.txt\n", inode(folder / "notes.txt")));
    write_text(box.path("outside/keep.txt"), "outside\n");
    fs::create_directory_symlink("../outside", folder / ".equibal-staging-0000000000000001");
    // frames/ a symlink to a folder outside, and a real staging folder whose journal names a file there by
    // its true inode.
    fs::create_directories(box.path("elsewhere"));
    write_text(box.path("elsewhere/frame_0000.png"), "the user's image\n");
    fs::create_directory_symlink("../elsewhere", folder / "frames");
    const fs::path planted = folder / ".equibal-staging-0000000000000002";
    fs::create_directories(planted / "files");
    write_text(planted / "journal",
               fmt::format("equibal journal 2\nR {} 0 frames/frame_0000.png\n", inode(box.path("elsewhere/frame_0000.png"))));

    const Warnings warnings;
    equibal::io::write_files(folder, {{"results.json", "new\n"}});
    CHECK(read_text(folder / "notes.txt") == "the user's notes\n");
    CHECK(read_text(box.path("outside/keep.txt")) == "outside\n");
    CHECK(fs::exists(box.path("outside/journal")));
    CHECK(read_text(box.path("elsewhere/frame_0000.png")) == "the user's image\n");
    CHECK(read_text(folder / "results.json") == "new\n");
    // The symlinked staging folder is reported and left; the real one had a valid journal whose file is not
    // there (frames/ is not a folder of the output folder): nothing to undo, so it is removed.
    REQUIRE(warnings.lines.size() == 1);
    CHECK_THAT(warnings.lines[0], Contains("0000000000000001") && Contains("symlink"));
    CHECK(fs::is_symlink(fs::symlink_status(folder / ".equibal-staging-0000000000000001")));
    CHECK_FALSE(fs::exists(planted));
}

TEST_CASE("a journal that is not this version's, or whose inodes are not the folder's files, removes nothing",
          "[robust][output][hostile]") {
    const Box box;
    const fs::path folder = box.path("F");
    equibal::io::write_files(folder, {{"results.json", "old results\n"}, {"curves.csv", "old curves\n"}});
    // Journals of equibal before issue 14 (names only): taken at their word they removed results.json.
    fs::create_directories(folder / ".equibal-staging-00000000000000a1");
    write_text(folder / ".equibal-staging-00000000000000a1/journal", "results.json\n");
    // This version's format, but the inode is not that of the folder's file: not what that commit put there.
    fs::create_directories(folder / ".equibal-staging-00000000000000a2");
    write_text(folder / ".equibal-staging-00000000000000a2/journal",
               fmt::format("equibal journal 2\nR {} 0 curves.csv\n", inode(folder / "curves.csv") + 1));
    // A name that is not a plain relative name, and a folder name equibal does not make.
    fs::create_directories(folder / ".equibal-staging-00000000000000a3");
    write_text(folder / ".equibal-staging-00000000000000a3/journal", "equibal journal 2\nR 1 0 /etc/passwd\n");
    fs::create_directories(folder / ".equibal-staging-not-hex");

    const Warnings warnings;
    equibal::io::write_files(folder, {{"other.txt", "other\n"}});
    CHECK(read_text(folder / "results.json") == "old results\n");
    CHECK(read_text(folder / "curves.csv") == "old curves\n");
    CHECK(warnings.lines.size() == 3);  // a1 (old format), a3 (the name), not-hex; a2 is valid and changes nothing
    CHECK_FALSE(fs::exists(folder / ".equibal-staging-00000000000000a2"));
    CHECK(fs::exists("/etc/passwd"));

    if (::geteuid() == 0) {  // a staging folder of another user is left alone (needs root to make one)
        const fs::path theirs = folder / ".equibal-staging-00000000000000b1";
        fs::create_directories(theirs);
        write_text(theirs / "journal", fmt::format("equibal journal 2\nR {} 0 results.json\n", inode(folder / "results.json")));
        REQUIRE(::chown(theirs.c_str(), 65534, 65534) == 0);
        const Warnings more;
        equibal::io::write_files(folder, {{"other.txt", "other again\n"}});
        CHECK(read_text(folder / "results.json") == "old results\n");
        CHECK_THAT(more.lines.back(), Contains("b1") && Contains("another user"));
    }
}

TEST_CASE("stale frames are removed in the commit, and stay when the commit fails", "[robust][output][hostile]") {
    const Box box;
    const fs::path folder = box.path("F");
    std::vector<equibal::io::OutputFile> long_run, short_run;
    for (int k = 0; k < 12; ++k) long_run.push_back({equibal::render::frame_file_name(k), "long"});
    for (int k = 0; k < 3; ++k) short_run.push_back({equibal::render::frame_file_name(k), "short"});
    const std::vector<equibal::io::StaleFiles> stale = {{"frames", equibal::render::is_frame_file_name}};
    equibal::io::write_files(folder, long_run);
    write_text(folder / "frames/notes.txt", "not a frame: stays\n");

    // A commit that fails (a folder in the way of one of its files) removes no stale frame either.
    fs::create_directories(folder / "animation.gif");
    std::vector<equibal::io::OutputFile> blocked = short_run;
    blocked.push_back({"animation.gif", "gif"});
    CHECK_THROWS_AS(equibal::io::write_files(folder, blocked, stale), equibal::io::OutputError);
    for (int k = 0; k < 12; ++k) CHECK(read_text(folder / equibal::render::frame_file_name(k)) == "long");

    equibal::io::write_files(folder, short_run, stale);
    std::vector<std::string> left;
    for (const auto& e : fs::directory_iterator(folder / "frames")) left.push_back(e.path().filename().string());
    std::sort(left.begin(), left.end());
    CHECK(left == std::vector<std::string>{"frame_0000.png", "frame_0001.png", "frame_0002.png", "notes.txt"});
    CHECK(equibal::render::is_frame_file_name("frame_0042.png"));
    CHECK(equibal::render::is_frame_file_name("frame_12345.png"));
    CHECK_FALSE(equibal::render::is_frame_file_name("frame_042.png"));
    CHECK_FALSE(equibal::render::is_frame_file_name("frame_00x2.png"));
}

TEST_CASE("concurrent long and short animations into one folder never leave a mix of frames",
          "[robust][output][hostile]") {
    const Box box;
    const fs::path folder = box.path("F");
    fs::create_directories(folder);
    // Two writers commit in a loop, each set tagged in every file: 24 frames and 4 frames. A reader takes the
    // folder's lock (shared) between commits and checks that the video and every frame are of one set and
    // that the set is whole. Before issue 14 the short set's stale frames were removed after its commit,
    // outside the lock, so the long set could be left without most of its frames.
    auto writer = [&](int frames, char tag) {
        for (int round = 0; round < 40; ++round) {
            std::vector<equibal::io::OutputFile> files;
            const std::string content = fmt::format("{}{}", tag, round);
            for (int k = 0; k < frames; ++k) files.push_back({equibal::render::frame_file_name(k), content});
            files.push_back({"animation.mp4", content});
            equibal::io::write_files(folder, files, {{"frames", equibal::render::is_frame_file_name}});
        }
    };
    std::vector<pid_t> children;
    for (const auto& [frames, tag] : {std::pair{24, 'L'}, std::pair{4, 'S'}}) {
        const pid_t child = fork();
        REQUIRE(child >= 0);
        if (child == 0) {
            try {
                writer(frames, tag);
            } catch (...) {
                std::_Exit(3);
            }
            std::_Exit(0);
        }
        children.push_back(child);
    }
    int checked = 0, mixed = 0;
    for (bool running = true; running;) {
        running = false;
        for (pid_t c : children) running = running || ::waitpid(c, nullptr, WNOHANG) == 0;
        const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
        REQUIRE(fd >= 0);
        ::flock(fd, LOCK_SH);
        // Each commit exchanges the folder with its next generation (issue 21): the lock holds the folder
        // still only while the path names the folder locked.
        struct stat locked {}, named{};
        const bool current = ::fstat(fd, &locked) == 0 && ::stat(folder.c_str(), &named) == 0 && locked.st_ino == named.st_ino;
        if (current && fs::exists(folder / "animation.mp4")) {
            const std::string mp4 = read_text(folder / "animation.mp4");
            int frames = 0;
            bool same = true;
            for (const auto& e : fs::directory_iterator(folder / "frames")) {
                ++frames;
                same = same && read_text(e.path()) == mp4;
            }
            ++checked;
            if (!same || frames != (mp4[0] == 'L' ? 24 : 4)) ++mixed;
        }
        ::close(fd);
        ::usleep(500);
    }
    INFO(checked << " checks");
    CHECK(checked > 0);
    CHECK(mixed == 0);
}
