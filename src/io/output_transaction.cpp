#include "output_transaction.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <utility>

#include <dirent.h>
#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/xattr.h>
#include <unistd.h>

#include <fmt/format.h>

#include "messages.hpp"
#include "results.hpp"

namespace equibal::io {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kStagingPrefix = ".equibal-staging-";
// The next generation of the folder, beside it in its parent while the commit exchanges the two, and the
// earlier one there after the exchange, until it is removed: kNextPrefix and the staging folder's 16 hex digits.
constexpr std::string_view kNextPrefix = ".equibal-next-";

// A file descriptor, closed on every path out (the flock on it goes with it).
class Descriptor {
public:
    Descriptor() = default;
    explicit Descriptor(int fd) : fd_(fd) {}
    Descriptor(Descriptor&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
    Descriptor& operator=(Descriptor&& other) noexcept {
        if (this != &other) {
            reset();
            fd_ = std::exchange(other.fd_, -1);
        }
        return *this;
    }
    ~Descriptor() { reset(); }
    int get() const { return fd_; }
    int release() { return std::exchange(fd_, -1); }
    explicit operator bool() const { return fd_ >= 0; }
    void reset() {
        if (fd_ >= 0) ::close(fd_);
        fd_ = -1;
    }

private:
    int fd_ = -1;
};

[[noreturn]] void fail(std::string_view what, const fs::path& path, int error) {
    throw OutputError(fmt::format("cannot {} {}: {}", what, escaped_path(path.string()), std::strerror(error)));
}

Descriptor open_folder(const fs::path& folder) {
    return Descriptor(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
}

bool same_file(int fd, const fs::path& path) {
    struct stat a {
    }, b{};
    return ::fstat(fd, &a) == 0 && ::stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

// The real parent of the folder open as `folder` (symlinks and "." resolved), where an exchanging commit puts
// the next generation beside it; invalid for "/" or where the path no longer names that folder. `base` gets
// the folder's name in it.
Descriptor open_parent_of(int folder, const fs::path& path, std::string* base = nullptr) {
    std::error_code ec;
    const fs::path real = fs::canonical(path, ec);
    if (ec || !real.has_relative_path()) return Descriptor();
    Descriptor parent = open_folder(real.parent_path());
    struct stat in_parent {}, itself{};
    if (!parent || ::fstatat(parent.get(), real.filename().c_str(), &in_parent, AT_SYMLINK_NOFOLLOW) != 0 ||
        ::fstat(folder, &itself) != 0 || in_parent.st_dev != itself.st_dev || in_parent.st_ino != itself.st_ino)
        return Descriptor();
    if (base) *base = real.filename().string();
    return parent;
}

bool exists_no_follow(const fs::path& path) {
    struct stat s {};
    return ::lstat(path.c_str(), &s) == 0;
}

bool is_folder_no_follow(const fs::path& path) {
    struct stat s {};
    return ::lstat(path.c_str(), &s) == 0 && S_ISDIR(s.st_mode);
}

// mkdir -p that reports the folders it made, outermost first, so that a failure can remove exactly those.
std::vector<fs::path> make_folders(const fs::path& folder) {
    std::vector<fs::path> made;
    fs::path prefix;
    for (const fs::path& part : folder) {
        prefix /= part;
        if (part == "/" || part.empty()) continue;
        if (::mkdir(prefix.c_str(), 0777) == 0) {
            made.push_back(prefix);
            continue;
        }
        const int error = errno;
        struct stat s {};
        if (error == EEXIST && ::stat(prefix.c_str(), &s) == 0 && S_ISDIR(s.st_mode)) continue;
        for (auto it = made.rbegin(); it != made.rend(); ++it) ::rmdir(it->c_str());
        if (error == EEXIST)
            throw OutputError(fmt::format("cannot write results to {}: {} exists and is not a folder",
                                          escaped_path(folder.string()), escaped_path(prefix.string())));
        throw OutputError(fmt::format("cannot write results to {}: cannot create {}: {}", escaped_path(folder.string()),
                                      escaped_path(prefix.string()), std::strerror(error)));
    }
    return made;
}

void remove_made_folders(const std::vector<fs::path>& made) {
    for (auto it = made.rbegin(); it != made.rend(); ++it) ::rmdir(it->c_str());  // only while empty
}

std::string random_name() {
    static std::mt19937_64 generator{std::random_device{}()};
    return fmt::format("{}{:016x}", kStagingPrefix, generator());
}

// The temporaries that equibal 0.1 wrote next to its outputs: .<name>.<16 hex digits>.tmp
bool is_old_temporary(const std::string& name) {
    constexpr std::size_t kSuffix = 1 + 16 + 4;  // .<hex>.tmp
    if (name.size() < 1 + 1 + kSuffix || name[0] != '.' || !name.ends_with(".tmp")) return false;
    const std::string_view hex = std::string_view(name).substr(name.size() - kSuffix + 1, 16);
    return name[name.size() - kSuffix] == '.' &&
           std::all_of(hex.begin(), hex.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

// A relative path of plain components: no "." or "..", no control character (a journal line holds it).
bool has_plain_components(std::string_view name) {
    bool plain = !name.empty() && name.front() != '/' && name.back() != '/';
    for (std::size_t begin = 0; plain && begin <= name.size();) {
        const std::size_t end = std::min(name.find('/', begin), name.size());
        const std::string_view part = name.substr(begin, end - begin);
        plain = !part.empty() && part != "." && part != ".." && std::none_of(part.begin(), part.end(), [](char c) {
            const auto u = static_cast<unsigned char>(c);
            return c == '\\' || u < 0x20 || u == 0x7f;
        });
        begin = end + 1;
    }
    return plain;
}

// Each name of a transaction is a relative path of plain components.
void check_name(std::string_view name) {
    if (!has_plain_components(name) || name.starts_with(kStagingPrefix))
        throw OutputError(fmt::format("cannot write \"{}\": not a plain relative file name", escaped(name)));
}

void write_file(const fs::path& path, std::string_view content) {
    Descriptor fd(::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666));
    if (!fd) fail("create", path, errno);
    for (std::size_t done = 0; done < content.size();) {
        const ssize_t n = ::write(fd.get(), content.data() + done, content.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail("write", path, errno);
        done += static_cast<std::size_t>(n);
    }
    if (::close(fd.release()) != 0) fail("write", path, errno);  // a delayed write error (NFS, quota) shows here
}

// The first line of every journal this version writes; a staging folder whose journal does not start with it
// was not written by this program (or by an older one, whose journals named files only) and is left alone.
constexpr std::string_view kJournalHeader = "equibal journal 2";

// The folders this program makes: the prefix (kStagingPrefix, kNextPrefix) and 16 lowercase hex digits.
bool is_generated_name(std::string_view name, std::string_view prefix) {
    if (!name.starts_with(prefix) || name.size() != prefix.size() + 16) return false;
    const std::string_view hex = name.substr(prefix.size());
    return std::all_of(hex.begin(), hex.end(), [](char c) { return (c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'); });
}

// Whether `name` is what check_name() lets a transaction write: a relative path of plain components.
bool is_plain_name(std::string_view name) {
    try {
        check_name(name);
        return true;
    } catch (const OutputError&) {
        return false;
    }
}

// The folder holding `name` below the folder open as `root`, opened without following a symlink at any step
// (so that a planted "frames -> /elsewhere" cannot make a roll-back or a removal reach out of the folder);
// an invalid descriptor if any step is not a real folder.
Descriptor open_parent_no_follow(int root, std::string_view name) {
    Descriptor at(::fcntl(root, F_DUPFD_CLOEXEC, 0));
    for (std::size_t begin = 0;;) {
        const std::size_t slash = name.find('/', begin);
        if (slash == std::string_view::npos || !at) return at;
        const std::string part(name.substr(begin, slash - begin));
        at = Descriptor(::openat(at.get(), part.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        begin = slash + 1;
    }
}

std::string leaf(std::string_view name) { return std::string(name.substr(name.rfind('/') + 1)); }

// The inode of `name` below `root`, not following symlinks; 0 if there is none, or it is not a regular file.
ino_t regular_inode(int root, std::string_view name) {
    const Descriptor parent = open_parent_no_follow(root, name);
    struct stat s {};
    if (!parent || ::fstatat(parent.get(), leaf(name).c_str(), &s, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(s.st_mode))
        return 0;
    return s.st_ino;
}

// The names in the folder open as `folder` ("." and ".." aside).
std::vector<std::string> entries_of(int folder) {
    std::vector<std::string> entries;
    const int copy = ::fcntl(folder, F_DUPFD_CLOEXEC, 0);
    DIR* dir = copy < 0 ? nullptr : ::fdopendir(copy);
    if (dir == nullptr) {
        if (copy >= 0) ::close(copy);
        return entries;
    }
    ::rewinddir(dir);  // the duplicate shares the position of `folder`
    while (const dirent* e = ::readdir(dir)) {
        const std::string_view entry = e->d_name;
        if (entry != "." && entry != "..") entries.emplace_back(entry);
    }
    ::closedir(dir);
    return entries;
}

// Deeper than this many folders, removal stops: a staging folder of this program holds files/, previous/ and
// scratch/ with frames/ in them, and a planted one ten thousand folders deep would otherwise drive the
// recursion below through the stack (issue 21: 19,000 levels overflowed a 4 MiB stack). What is deeper stays.
constexpr int kMaxRemovalDepth = 16;
void remove_tree_at(int at, const std::string& name, int depth = 0);

// Removes everything inside the folder open as `folder`, never following a symlink (one inside is removed
// itself, not what it points to). Best effort: what cannot be removed, or lies deeper than kMaxRemovalDepth,
// stays.
void remove_contents(int folder, int depth = 0) {
    for (const std::string& entry : entries_of(folder)) {
        struct stat s {};
        if (::fstatat(folder, entry.c_str(), &s, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(s.st_mode))
            remove_tree_at(folder, entry, depth + 1);
        else
            ::unlinkat(folder, entry.c_str(), 0);
    }
}

// Removes the folder `name` inside the folder open as `at` and everything in it (a file or a symlink there:
// itself only).
void remove_tree_at(int at, const std::string& name, int depth) {
    if (depth > kMaxRemovalDepth) return;
    const Descriptor fd(::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    if (!fd) {
        ::unlinkat(at, name.c_str(), 0);
        return;
    }
    remove_contents(fd.get(), depth);
    ::unlinkat(at, name.c_str(), AT_REMOVEDIR);
}

// One line of a journal, with the inode numbers that let a roll-back tell the commit's own files from
// anything else. The renaming commit (the fallback) writes R and D lines: a file the commit wrote (R) or
// removed as stale (D); `written` is the staged file renamed into place (0 for D), `previous` the old file
// linked into previous/ (0 where there was none). The exchanging commit writes M and X lines: a folder it
// moved from the folder into the next generation (M, `written` its inode), and the generation beside the
// folder in its parent that a roll-back removes (X, `written` its inode).
struct JournalEntry {
    char kind = 0;
    unsigned long long written = 0, previous = 0;
    std::string name;
};

// Reads a journal; nullopt-like (false) with `why` set if it is not one this program wrote.
bool read_journal(int staging, std::vector<JournalEntry>& entries, std::string& why) {
    const int fd = ::openat(staging, "journal", O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) return true;  // it never began to rename: nothing of the folder changed
        why = "its journal cannot be opened (a symlink?)";
        return false;
    }
    std::FILE* file = ::fdopen(fd, "r");
    if (file == nullptr) {
        ::close(fd);
        why = "its journal cannot be read";
        return false;
    }
    const std::unique_ptr<std::FILE, decltype(&std::fclose)> closer(file, &std::fclose);
    struct stat s {};
    if (::fstat(fd, &s) != 0 || !S_ISREG(s.st_mode) || s.st_uid != ::geteuid()) {
        why = "its journal is not a regular file of this user";
        return false;
    }
    std::string text;
    char buffer[8192];
    for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, file)) > 0;) {
        text.append(buffer, n);
        if (text.size() > (64u << 20)) {
            why = "its journal is too long";
            return false;
        }
    }
    std::size_t at = 0;
    auto next_line = [&](std::string& line) {
        if (at >= text.size()) return false;
        const std::size_t end = text.find('\n', at);
        if (end == std::string::npos) {  // a journal is complete (written, then renamed) or absent
            why = "its journal's last line is cut";
            return false;
        }
        line = text.substr(at, end - at);
        at = end + 1;
        return true;
    };
    std::string line;
    if (!next_line(line) || line != kJournalHeader) {
        if (why.empty()) why = "its journal is not one this version of equibal writes";
        return false;
    }
    while (next_line(line)) {
        JournalEntry e;
        int consumed = 0;
        if (std::sscanf(line.c_str(), "%c %llu %llu %n", &e.kind, &e.written, &e.previous, &consumed) != 3 ||
            consumed <= 0 || std::string_view("RDMX").find(e.kind) == std::string_view::npos) {
            why = fmt::format("its journal has a line that is not an entry (\"{}\")", escaped(line));
            return false;
        }
        e.name = line.substr(static_cast<std::size_t>(consumed));
        const bool valid = e.kind == 'X'   ? is_generated_name(e.name, kNextPrefix)
                           : e.kind == 'M' ? has_plain_components(e.name)
                                           : is_plain_name(e.name) && !e.name.starts_with(".");
        if (!valid) {
            why = fmt::format("its journal names \"{}\", not a file this program writes in the folder", escaped(e.name));
            return false;
        }
        entries.push_back(std::move(e));
    }
    return why.empty();
}

// Rolls back the commit of an abandoned staging folder (open as `staging`, inside the folder open as
// `folder`) from its journal. Only what that commit provably did is undone: a file is put back or removed
// only where the folder holds the very file (same inode) that the commit renamed in, and an old file is
// restored only from previous/ with the inode the journal recorded. Every path stays inside the folder:
// names are plain relative names checked as when they were written, and no symlink is followed.
//
// An exchanging commit's journal (M and X) is undone by moving the folders it took into the next generation
// back, each only where that generation holds the folder of the recorded inode and the folder has nothing of
// that name, and by removing the generation beside the folder (`parent`: the folder's parent, open) when it
// is a real folder of this user with the recorded inode and a generated name. Killed before the exchange,
// the folder is the earlier one and that generation the unfinished next one; after it, the folder is the
// new one and the generation the earlier one (its journal is in a staging folder of the new one).
void roll_back_exchange(int folder, int staging, int parent, const std::vector<JournalEntry>& entries) {
    const auto next = std::find_if(entries.begin(), entries.end(), [](const JournalEntry& e) { return e.kind == 'X'; });
    if (next == entries.end()) return;
    const auto folder_of_inode = [](int at, const std::string& name, unsigned long long inode) {
        Descriptor fd(::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        struct stat s {};
        if (fd && (::fstat(fd.get(), &s) != 0 || s.st_ino != inode || s.st_uid != ::geteuid())) fd.reset();
        return fd;
    };
    // Not yet moved beside the folder, the next generation is the staging folder's files/.
    Descriptor generation = folder_of_inode(staging, "files", next->written);
    const bool beside = !generation && parent >= 0;
    if (beside) generation = folder_of_inode(parent, next->name, next->written);
    if (!generation) return;
    for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
        if (it->kind != 'M') continue;
        const Descriptor from = open_parent_no_follow(generation.get(), it->name), to = open_parent_no_follow(folder, it->name);
        const std::string base = leaf(it->name);
        struct stat s {};
        if (!from || !to || ::fstatat(to.get(), base.c_str(), &s, AT_SYMLINK_NOFOLLOW) == 0) continue;
        if (::fstatat(from.get(), base.c_str(), &s, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(s.st_mode) && s.st_ino == it->written)
            ::renameat(from.get(), base.c_str(), to.get(), base.c_str());
    }
    if (beside) remove_tree_at(parent, next->name);
}

bool roll_back_abandoned(int folder, int staging, int parent, std::string& why) {
    std::vector<JournalEntry> entries;
    if (!read_journal(staging, entries, why)) return false;
    roll_back_exchange(folder, staging, parent, entries);
    const Descriptor previous(::openat(staging, "previous", O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
    for (auto it = entries.rbegin(); it != entries.rend(); ++it) {
        const JournalEntry& e = *it;
        if (e.kind != 'R' && e.kind != 'D') continue;
        const ino_t target = regular_inode(folder, e.name);
        const bool restorable = e.previous != 0 && previous && regular_inode(previous.get(), e.name) == e.previous;
        const Descriptor target_parent = open_parent_no_follow(folder, e.name);
        if (!target_parent) continue;  // the folder on the way is gone or is not a folder: nothing of ours there
        const std::string base = leaf(e.name);
        if (e.kind == 'R') {
            if (target == 0 || target != e.written) continue;  // not (or no longer) the file this commit put there
            if (restorable) {
                const Descriptor from = open_parent_no_follow(previous.get(), e.name);
                if (from) ::renameat(from.get(), base.c_str(), target_parent.get(), base.c_str());
            } else if (e.previous == 0) {
                ::unlinkat(target_parent.get(), base.c_str(), 0);  // a file this commit added
            }
        } else if (restorable) {  // 'D': a stale file this commit removed, back where it was
            struct stat s {};
            if (::fstatat(target_parent.get(), base.c_str(), &s, AT_SYMLINK_NOFOLLOW) == 0) continue;
            const Descriptor from = open_parent_no_follow(previous.get(), e.name);
            if (from) ::renameat(from.get(), base.c_str(), target_parent.get(), base.c_str());
        }
    }
    return true;
}

// Under the folder's lock: staging folders whose owner is gone (no lock on them) are rolled back and removed,
// and old temporaries go. What this program could not have written is left alone, with a warning: a
// folder of the staging prefix with another name, a symlink, a folder of another user, a journal that is
// not ours or names anything but plain file names of this folder.
void recover_abandoned(const fs::path& folder) {
    const Descriptor folder_fd = open_folder(folder);
    if (!folder_fd) return;
    const Descriptor parent = open_parent_of(folder_fd.get(), folder);
    std::error_code ec;
    std::vector<std::string> abandoned, temporaries;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.starts_with(kStagingPrefix))
            abandoned.push_back(name);
        else if (is_old_temporary(name) && it->is_regular_file(ec) && !it->is_symlink(ec))
            temporaries.push_back(name);
    }
    auto leave = [&](const std::string& name, std::string_view why) {
        // Once per process: recovery runs when staging begins and again at the commit.
        static std::mutex mutex;
        static std::set<std::string> warned;
        const std::lock_guard lock(mutex);
        if (!warned.insert((folder / name).string()).second) return;
        warn(fmt::format("left {} alone: {}; equibal did not write it as it is (remove it once you have looked)",
                         escaped_path((folder / name).string()), why));
    };
    for (const std::string& name : abandoned) {
        if (!is_generated_name(name, kStagingPrefix)) {
            leave(name, "not a name equibal gives its staging folders");
            continue;
        }
        const Descriptor fd(::openat(folder_fd.get(), name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        if (!fd) {
            leave(name, "not a folder (a symlink or a file)");
            continue;
        }
        struct stat s {};
        if (::fstat(fd.get(), &s) != 0 || s.st_uid != ::geteuid()) {
            leave(name, "a folder of another user");
            continue;
        }
        if (::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) continue;  // its owner is alive
        std::string why;
        if (!roll_back_abandoned(folder_fd.get(), fd.get(), parent.get(), why)) {
            leave(name, why);
            continue;
        }
        remove_tree_at(folder_fd.get(), name);
    }
    for (const std::string& t : temporaries) ::unlinkat(folder_fd.get(), t.c_str(), 0);
}

// The folder's lock: an exclusive flock on the output folder itself, held while the object lives. An
// exchanging commit replaces the folder by another one at the same path, so a lock taken on the folder that
// the path named before it is retaken on the one it names now.
Descriptor lock_folder(const fs::path& folder) {
    for (int attempt = 0;; ++attempt) {
        Descriptor fd = open_folder(folder);
        if (!fd) fail("open the output folder", folder, errno);
        while (::flock(fd.get(), LOCK_EX) != 0)
            if (errno != EINTR) fail("lock the output folder", folder, errno);
        if (same_file(fd.get(), folder)) return fd;
        if (attempt == 1000)
            throw OutputError(fmt::format("cannot lock the output folder {}: it keeps being replaced",
                                          escaped_path(folder.string())));
    }
}

// Blocks the signals that end a process by default while a commit runs; they arrive once it is done.
class DeferSignals {
public:
    DeferSignals() {
        sigset_t set;
        sigemptyset(&set);
        for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, s);
        pthread_sigmask(SIG_BLOCK, &set, &previous_);
    }
    ~DeferSignals() { pthread_sigmask(SIG_SETMASK, &previous_, nullptr); }
    DeferSignals(const DeferSignals&) = delete;
    DeferSignals& operator=(const DeferSignals&) = delete;

private:
    sigset_t previous_;
};

}  // namespace

struct OutputTransaction::Staging {
    std::string name;                          // .equibal-staging-<random>, in the output folder
    // The way to it: /proc/self/fd/<lock> where /proc is mounted, so that this process still reaches it when
    // another run's exchanging commit has moved it into the folder's next generation (the same path, then a
    // folder of another inode); else <folder>/<name>, and a staging write at that very moment fails cleanly.
    fs::path path;
    Descriptor lock;                           // held while this transaction lives: the staging folder is in use
    ino_t inode = 0;                           // the staging folder's
    std::vector<fs::path> made_folders;        // the output folder and its parents, where this transaction made them
};

OutputTransaction::OutputTransaction(fs::path folder) : folder_(std::move(folder)) {
    if (folder_.empty()) throw OutputError("the output folder must not be empty");
}

OutputTransaction::~OutputTransaction() {
    if (!staging_) return;
    if (!committed_) remove_staging();
    staging_->lock.reset();
    if (!committed_) remove_made_folders(staging_->made_folders);
}

// Its contents through the descriptor, wherever another run's commit moved it; the folder itself by its name
// in the output folder, when it is there.
void OutputTransaction::remove_staging() {
    remove_contents(staging_->lock.get());
    const Descriptor folder = open_folder(folder_);
    struct stat s {};
    if (folder && ::fstatat(folder.get(), staging_->name.c_str(), &s, AT_SYMLINK_NOFOLLOW) == 0 &&
        s.st_ino == staging_->inode)
        ::unlinkat(folder.get(), staging_->name.c_str(), AT_REMOVEDIR);
}

void OutputTransaction::ensure_staging() {
    if (staging_) return;
    auto staging = std::make_unique<Staging>();
    // A concurrent run that fails may remove a folder it made between our mkdir and our lock, and one that
    // commits replaces the folder by its next generation: try again.
    for (int attempt = 0;; ++attempt) {
        std::error_code ec;
        if (fs::exists(fs::symlink_status(folder_, ec)) && !fs::is_directory(fs::status(folder_, ec)))
            throw OutputError(fmt::format("cannot write results to {}: it exists and is not a folder",
                                          escaped_path(folder_.string())));
        const std::vector<fs::path> made = make_folders(folder_);
        staging->made_folders.insert(staging->made_folders.end(), made.begin(), made.end());
        Descriptor folder_lock = open_folder(folder_);
        if (!folder_lock) {
            if (errno == ENOENT && attempt < 20) continue;
            fail("open the output folder", folder_, errno);
        }
        while (::flock(folder_lock.get(), LOCK_EX) != 0)
            if (errno != EINTR) fail("lock the output folder", folder_, errno);
        if (!same_file(folder_lock.get(), folder_)) {
            if (attempt < 1000) continue;
            throw OutputError(fmt::format("cannot lock the output folder {}: it keeps being replaced",
                                          escaped_path(folder_.string())));
        }
        // Made and locked under the folder's lock, so that no other run can take it for abandoned meanwhile.
        recover_abandoned(folder_);
        staging->name = random_name();
        const fs::path in_folder = folder_ / staging->name;
        if (::mkdirat(folder_lock.get(), staging->name.c_str(), 0700) != 0)
            fail("create the staging folder", in_folder, errno);
        staging->lock = Descriptor(
            ::openat(folder_lock.get(), staging->name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        struct stat s {};
        if (!staging->lock || ::flock(staging->lock.get(), LOCK_EX | LOCK_NB) != 0 ||
            ::mkdirat(staging->lock.get(), "files", 0700) != 0 || ::fstat(staging->lock.get(), &s) != 0) {
            const int error = errno;
            remove_tree_at(folder_lock.get(), staging->name);
            fail("create the staging folder", in_folder, error);
        }
        staging->inode = s.st_ino;
        const fs::path through_descriptor = fmt::format("/proc/self/fd/{}", staging->lock.get());
        staging->path = same_file(staging->lock.get(), through_descriptor) ? through_descriptor : in_folder;
        break;
    }
    staging_ = std::move(staging);
}

namespace {

// The folders of `name` below `root` ("frames" for "frames/frame_0000.png"), made where missing.
void make_parents(const fs::path& root, std::string_view name, std::vector<fs::path>* made) {
    const fs::path parent = fs::path(name).parent_path();
    fs::path prefix = root;
    for (const fs::path& part : parent) {
        prefix /= part;
        if (::mkdir(prefix.c_str(), 0777) == 0) {
            if (made) made->push_back(prefix);
        } else if (errno != EEXIST || !is_folder_no_follow(prefix)) {
            if (errno == EEXIST)
                throw OutputError(
                    fmt::format("cannot write {}: a file of that name is in the way", escaped_path(prefix.string())));
            fail("create the folder", prefix, errno);
        }
    }
}

}  // namespace

void OutputTransaction::add(std::string_view name, std::string_view content) {
    check_name(name);
    if (committed_) throw std::logic_error("OutputTransaction::add after commit");
    if (std::find(names_.begin(), names_.end(), name) != names_.end())
        throw std::invalid_argument(fmt::format("OutputTransaction: \"{}\" added twice", escaped(name)));
    ensure_staging();
    const fs::path files = staging_->path / "files";
    make_parents(files, name, nullptr);
    write_file(files / name, content);
    names_.emplace_back(name);
}

void OutputTransaction::add_file(std::string_view name, const fs::path& written) {
    check_name(name);
    if (committed_) throw std::logic_error("OutputTransaction::add_file after commit");
    if (std::find(names_.begin(), names_.end(), name) != names_.end())
        throw std::invalid_argument(fmt::format("OutputTransaction: \"{}\" added twice", escaped(name)));
    ensure_staging();
    const fs::path files = staging_->path / "files";
    make_parents(files, name, nullptr);
    const fs::path staged = files / name;
    if (::rename(written.c_str(), staged.c_str()) != 0) {
        if (errno != EXDEV) fail("move into the staging folder", written, errno);
        std::error_code ec;
        fs::copy_file(written, staged, ec);
        if (ec)
            throw OutputError(fmt::format("cannot copy {} into the staging folder: {}", escaped_path(written.string()),
                                          ec.message()));
        fs::remove(written, ec);
    }
    names_.emplace_back(name);
}

fs::path OutputTransaction::scratch_folder() {
    ensure_staging();
    const fs::path scratch = staging_->path / "scratch";
    if (::mkdir(scratch.c_str(), 0700) != 0 && errno != EEXIST) fail("create", scratch, errno);
    return scratch;
}

void OutputTransaction::remove_stale(std::string_view subfolder, std::function<bool(std::string_view)> is_ours) {
    check_name(subfolder);
    if (committed_) throw std::logic_error("OutputTransaction::remove_stale after commit");
    stale_.push_back({std::string(subfolder), std::move(is_ours)});
}

namespace {

// The inode of a file just checked to be a regular file (for the journal).
unsigned long long inode_of(const fs::path& path) {
    struct stat s {};
    if (::lstat(path.c_str(), &s) != 0) fail("read", path, errno);
    return static_cast<unsigned long long>(s.st_ino);
}

// Test hooks (tests/test_atomic_commit.cpp, tests/measure_commit_kills.sh). EQUIBAL_TEST_COMMIT_PAUSE_US: the
// commit sleeps that long after each of its steps, so that a test can kill it between any two.
// EQUIBAL_TEST_COMMIT_FALLBACK=1: the commit renames file by file, as where the exchange is not possible.
void pause_between_steps() {
    const char* value = std::getenv("EQUIBAL_TEST_COMMIT_PAUSE_US");
    const long pause = value ? std::atol(value) : 0L;
    if (pause > 0) ::usleep(static_cast<useconds_t>(pause));
}

bool exchange_disabled() {
    const char* value = std::getenv("EQUIBAL_TEST_COMMIT_FALLBACK");
    return value != nullptr && std::string_view(value) == "1";
}

Descriptor open_subfolder(int at, const std::string& name) {
    return Descriptor(::openat(at, name.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
}

// Whether this process works in the folder or below it: after an exchange it would work in the earlier one.
bool works_inside(const fs::path& folder) {
    std::error_code ec, ec_cwd;
    const fs::path real = fs::canonical(folder, ec), cwd = fs::current_path(ec_cwd);
    if (ec || ec_cwd) return true;
    return std::mismatch(real.begin(), real.end(), cwd.begin(), cwd.end()).first == real.end();
}

// Gives the next generation's folder `to` the group and mode of the folder `from` it replaces; false where
// it could not be the same folder to its users: another owner, or attributes (ACLs, labels) it would lose.
bool copy_attributes(int from, int to) {
    struct stat a {}, b{};
    if (::fstat(from, &a) != 0 || ::fstat(to, &b) != 0 || a.st_uid != ::geteuid()) return false;
    const ssize_t attributes = ::flistxattr(from, nullptr, 0);
    if (attributes > 0 || (attributes < 0 && errno != ENOTSUP)) return false;
    if (a.st_gid != b.st_gid && ::fchown(to, static_cast<uid_t>(-1), a.st_gid) != 0) return false;
    return ::fchmod(to, a.st_mode & 07777) == 0;
}

// The commit that any reader sees as one step (issue 21): the staging folder's files/, which holds the staged
// files, becomes the folder's next generation. Every entry of the folder that the commit neither replaces nor
// removes goes into it (files and symlinks hard-linked, folders moved, the subfolders it writes into merged
// the same way); it is moved beside the folder, into the folder's parent, and exchanged with the folder by
// one renameat2(RENAME_EXCHANGE): at every instant the folder's path names either the earlier generation
// or the next one, whole. What another process puts into the earlier folder while the commit runs is moved
// into the new one after the exchange, and the earlier generation is removed.
//
// run() returns false, with the folder as it was, where this is not possible: no renameat2 exchange on this
// file system or kernel, a parent that does not take the generation (not writable, another file
// system), the folder "/", a mount point, not this user's or carrying extended attributes, a file of it that
// cannot be hard-linked, or this process working inside it. The caller then renames file by file.
class ExchangingCommit {
public:
    ExchangingCommit(const fs::path& folder, int folder_fd, const fs::path& staging, std::string_view staging_name,
                     ino_t staging_inode, const std::vector<std::string>& names, const std::vector<std::string>& removed)
        : folder_(folder),
          folder_fd_(folder_fd),
          staging_(staging),
          next_name_(std::string(kNextPrefix) + std::string(staging_name.substr(kStagingPrefix.size()))),
          staging_inode_(staging_inode) {
        skipped_.insert(names.begin(), names.end());
        skipped_.insert(removed.begin(), removed.end());
    }

    bool run() {
        std::string base;
        parent_ = open_parent_of(folder_fd_, folder_, &base);
        parent_path_ = fs::path(folder_).parent_path();
        if (!parent_ || works_inside(folder_)) return false;
        const fs::path files = staging_ / "files";
        generation_ = Descriptor(::open(files.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC));
        // Locked like the folder it becomes, so that no other run commits into it before this one is done.
        struct stat earlier {}, next{};
        if (!generation_ || ::flock(generation_.get(), LOCK_EX | LOCK_NB) != 0 || ::fstat(folder_fd_, &earlier) != 0 ||
            ::fstat(generation_.get(), &next) != 0 || !carry(folder_fd_, generation_.get(), ""))
            return false;
        // Journals for a run killed from here on (roll_back_exchange): in the staging folder, read while the
        // folder is the earlier one; in a staging folder of the next generation, read once it is the folder.
        const std::string& name = next_name_;
        const std::string marker = random_name();
        std::string journal = fmt::format("{}\n", kJournalHeader);
        for (const Move& m : moves_) journal += fmt::format("M {} 0 {}\n", m.inode, m.name);
        try {
            if (::mkdirat(generation_.get(), marker.c_str(), 0700) != 0) return false;
            write_file(files / marker / "journal",
                       fmt::format("{}\nX {} 0 {}\n", kJournalHeader, static_cast<unsigned long long>(earlier.st_ino), name));
            write_file(staging_ / "journal.new",
                       journal + fmt::format("X {} 0 {}\n", static_cast<unsigned long long>(next.st_ino), name));
        } catch (const OutputError&) {
            return false;
        }
        if (::rename((staging_ / "journal.new").c_str(), (staging_ / "journal").c_str()) != 0) {
            ::unlink((staging_ / "journal.new").c_str());
            return false;
        }
        pause_between_steps();
        const auto give_up = [&] {
            undo_moves();
            ::unlink((staging_ / "journal").c_str());
            return false;
        };
        for (; moved_ < moves_.size(); ++moved_)
            if (!move(folder_fd_, generation_.get(), moves_[moved_].name)) return give_up();
        pause_between_steps();
        if (::renameat(AT_FDCWD, files.c_str(), parent_.get(), name.c_str()) != 0) return give_up();
        pause_between_steps();
        if (::renameat2(parent_.get(), name.c_str(), parent_.get(), base.c_str(), RENAME_EXCHANGE) != 0) {
            if (::renameat(parent_.get(), name.c_str(), AT_FDCWD, files.c_str()) == 0) return give_up();
            const int error = errno;
            undo_moves();  // the next generation cannot go back into the staging folder: the commit fails
            remove_tree_at(parent_.get(), name);
            fail("move back into the staging folder", parent_path_ / name, error);
        }
        // The commit point: the folder is the next generation.
        pause_between_steps();
        take_late_arrivals(folder_fd_, generation_.get(), "");
        remove_tree_at(parent_.get(), name);  // the earlier generation, and the staging folder in it
        pause_between_steps();
        remove_tree_at(generation_.get(), marker);
        return true;
    }

private:
    struct Move {
        std::string name;
        unsigned long long inode;
    };

    // Completes the generation folder `to` with what the folder `from` (at `prefix` below the output folder)
    // keeps; false where it cannot.
    bool carry(int from, int to, const std::string& prefix) {
        if (!copy_attributes(from, to)) return false;
        for (const std::string& entry : entries_of(from)) {
            const std::string name = prefix + entry;
            struct stat s {}, t{};
            if (::fstatat(from, entry.c_str(), &s, AT_SYMLINK_NOFOLLOW) != 0) continue;  // gone meanwhile
            if ((prefix.empty() && s.st_ino == staging_inode_) || skipped_.count(name)) continue;
            if (!S_ISDIR(s.st_mode)) {
                // Fails for a file of another user under fs.protected_hardlinks, for instance.
                if (::linkat(from, entry.c_str(), to, entry.c_str(), 0) != 0) return false;
                linked_[name] = s.st_ino;
            } else if (::fstatat(to, entry.c_str(), &t, AT_SYMLINK_NOFOLLOW) == 0 && S_ISDIR(t.st_mode)) {
                const Descriptor a = open_subfolder(from, entry), b = open_subfolder(to, entry);  // written into
                if (!a || !b || !carry(a.get(), b.get(), name + "/")) return false;
                merged_.insert(name);
            } else {
                if (!has_plain_components(name)) return false;  // a journal line could not name it
                moves_.push_back({name, static_cast<unsigned long long>(s.st_ino)});
            }
        }
        return true;
    }

    static bool move(int from_root, int to_root, const std::string& name) {
        const Descriptor from = open_parent_no_follow(from_root, name), to = open_parent_no_follow(to_root, name);
        const std::string base = leaf(name);
        return from && to && ::renameat(from.get(), base.c_str(), to.get(), base.c_str()) == 0;
    }

    void undo_moves() {
        for (; moved_ > 0; --moved_) move(generation_.get(), folder_fd_, moves_[moved_ - 1].name);
    }

    // After the exchange, `from` in the earlier generation and `to` in the new one: what another process put
    // into the folder while the commit ran (a file other than the one linked, a folder not moved) goes into
    // the new one, where it has nothing of that name but what the commit linked from the earlier folder.
    void take_late_arrivals(int from, int to, const std::string& prefix) {
        for (const std::string& entry : entries_of(from)) {
            const std::string name = prefix + entry;
            struct stat s {}, t{};
            if (::fstatat(from, entry.c_str(), &s, AT_SYMLINK_NOFOLLOW) != 0) continue;
            if ((prefix.empty() && s.st_ino == staging_inode_) || skipped_.count(name)) continue;
            if (merged_.count(name)) {
                const Descriptor a = open_subfolder(from, entry), b = open_subfolder(to, entry);
                if (a && b) take_late_arrivals(a.get(), b.get(), name + "/");
                continue;
            }
            const auto linked = linked_.find(name);
            if (linked != linked_.end() && linked->second == s.st_ino) continue;  // carried
            const bool free = ::fstatat(to, entry.c_str(), &t, AT_SYMLINK_NOFOLLOW) != 0;
            if (free || (linked != linked_.end() && t.st_ino == linked->second && !S_ISDIR(t.st_mode)))
                ::renameat(from, entry.c_str(), to, entry.c_str());
        }
    }

    const fs::path& folder_;
    const int folder_fd_;
    const fs::path& staging_;
    const std::string next_name_;  // the generation's name beside the folder
    const ino_t staging_inode_;
    std::set<std::string> skipped_;             // the names the commit replaces or removes
    std::map<std::string, ino_t> linked_;       // files linked from the folder, by name: their inodes
    std::set<std::string> merged_;              // subfolders the commit writes into
    std::vector<Move> moves_;                   // folders to move from the folder into the generation
    std::size_t moved_ = 0;
    Descriptor parent_, generation_;
    fs::path parent_path_;  // for messages
};

}  // namespace

void OutputTransaction::commit() {
    if (committed_) throw std::logic_error("OutputTransaction::commit twice");
    if (names_.empty() && stale_.empty()) {
        committed_ = true;
        return;
    }
    ensure_staging();
    const DeferSignals defer;
    const Descriptor folder_lock = lock_folder(folder_);
    recover_abandoned(folder_);  // another run's half-done commit is undone before ours

    // The stale files, listed under the lock: what is there now, not what was there when the run began, so
    // that a concurrent run's files are either all replaced by ours or all left (issue 14).
    std::vector<std::string> removed;
    for (const Stale& stale : stale_) {
        const fs::path sub = folder_ / stale.subfolder;
        if (!is_folder_no_follow(sub)) continue;
        std::error_code ec;
        for (fs::directory_iterator it(sub, ec), end; !ec && it != end; it.increment(ec)) {
            const std::string file = it->path().filename().string();
            const std::string name = stale.subfolder + "/" + file;
            if (!it->is_symlink(ec) && it->is_regular_file(ec) && stale.is_ours(file) &&
                std::find(names_.begin(), names_.end(), name) == names_.end())
                removed.push_back(name);
        }
    }
    std::sort(removed.begin(), removed.end());

    const fs::path files = staging_->path / "files", previous = staging_->path / "previous";
    std::vector<fs::path> made_subfolders;
    std::vector<char> had_previous(names_.size(), 0);
    std::size_t renamed = 0, unlinked = 0;
    // Puts the folder back as it was: old files renamed back, new ones removed, subfolders we made removed.
    auto undo = [&] {
        for (std::size_t k = unlinked; k-- > 0;) ::rename((previous / removed[k]).c_str(), (folder_ / removed[k]).c_str());
        for (std::size_t k = renamed; k-- > 0;) {
            const fs::path target = folder_ / names_[k];
            if (had_previous[k])
                ::rename((previous / names_[k]).c_str(), target.c_str());
            else
                ::unlink(target.c_str());
        }
        remove_made_folders(made_subfolders);
    };
    try {
        if (::mkdir(previous.c_str(), 0700) != 0 && errno != EEXIST) fail("create", previous, errno);
        // Everything that can fail without changing the folder, first: the folders on the way, each old file
        // linked into the staging folder (which fails for a file that cannot be replaced).
        std::string journal = std::string(kJournalHeader) + "\n";
        for (std::size_t k = 0; k < names_.size(); ++k) {
            const fs::path target = folder_ / names_[k];
            make_parents(folder_, names_[k], &made_subfolders);
            if (is_folder_no_follow(target))
                throw OutputError(
                    fmt::format("cannot write {}: a folder of that name is in the way", escaped_path(target.string())));
            unsigned long long old_inode = 0;
            if (exists_no_follow(target)) {
                make_parents(previous, names_[k], nullptr);
                if (::linkat(AT_FDCWD, target.c_str(), AT_FDCWD, (previous / names_[k]).c_str(), 0) != 0)
                    fail("replace", target, errno);
                had_previous[k] = 1;
                old_inode = inode_of(previous / names_[k]);
            }
            journal += fmt::format("R {} {} {}\n", inode_of(files / names_[k]), old_inode, names_[k]);
        }
        for (const std::string& name : removed) {
            const fs::path target = folder_ / name;
            make_parents(previous, name, nullptr);
            if (::linkat(AT_FDCWD, target.c_str(), AT_FDCWD, (previous / name).c_str(), 0) != 0)
                fail("remove", target, errno);
            journal += fmt::format("D 0 {} {}\n", inode_of(previous / name), name);
        }
        if (!exchange_disabled() && ExchangingCommit(folder_, folder_lock.get(), staging_->path, staging_->name,
                                                     staging_->inode, names_, removed)
                                        .run()) {
            committed_ = true;
            removed_ = std::move(removed);
            return;
        }
        // The fallback, file by file: each rename is atomic, the set is not (a reader may see old and new files
        // together until the last rename, and a run killed meanwhile leaves them so until the next run in the
        // folder rolls its commit back). The journal lets that run undo it.
        write_file(staging_->path / "journal.new", journal);
        if (::rename((staging_->path / "journal.new").c_str(), (staging_->path / "journal").c_str()) != 0)
            fail("write", staging_->path / "journal", errno);
        pause_between_steps();
        for (; renamed < names_.size(); ++renamed) {
            const fs::path target = folder_ / names_[renamed];
            if (::rename((files / names_[renamed]).c_str(), target.c_str()) != 0) fail("replace", target, errno);
            pause_between_steps();
        }
        for (; unlinked < removed.size(); ++unlinked) {
            const fs::path target = folder_ / removed[unlinked];
            if (::unlink(target.c_str()) != 0) fail("remove", target, errno);
            pause_between_steps();
        }
    } catch (...) {
        undo();
        ::unlink((staging_->path / "journal").c_str());  // undone: nothing for a later run to roll back
        throw;
    }
    // The commit point: without its journal, a staging folder left by a process killed now is only removed.
    ::unlink((staging_->path / "journal").c_str());
    committed_ = true;
    removed_ = std::move(removed);
    remove_staging();
}

}  // namespace equibal::io
