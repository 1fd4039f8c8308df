#include "output_transaction.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <random>
#include <stdexcept>
#include <utility>

#include <fcntl.h>
#include <pthread.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fmt/format.h>

#include "messages.hpp"
#include "results.hpp"

namespace equibal::io {

namespace {

namespace fs = std::filesystem;

constexpr std::string_view kStagingPrefix = ".equibal-staging-";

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

// Each name of a transaction is a relative path of plain components.
void check_name(std::string_view name) {
    bool plain = !name.empty() && name.front() != '/' && name.back() != '/' && !name.starts_with(kStagingPrefix);
    for (std::size_t begin = 0; plain && begin <= name.size();) {
        const std::size_t end = std::min(name.find('/', begin), name.size());
        const std::string_view part = name.substr(begin, end - begin);
        plain = !part.empty() && part != "." && part != ".." && std::none_of(part.begin(), part.end(), [](char c) {
            const auto u = static_cast<unsigned char>(c);
            return c == '\\' || u < 0x20 || u == 0x7f;
        });
        begin = end + 1;
    }
    if (!plain) throw OutputError(fmt::format("cannot write \"{}\": not a plain relative file name", escaped(name)));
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

// Rolls back the commit of an abandoned staging folder from its journal: each file it had replaced is put
// back (a rename of a hard link onto the same file changes nothing), each file it had added is removed.
void roll_back_abandoned(const fs::path& folder, const fs::path& staging) {
    std::FILE* journal = std::fopen((staging / "journal").c_str(), "r");
    if (!journal) return;  // it never began to rename: nothing of the folder changed
    const std::unique_ptr<std::FILE, decltype(&std::fclose)> closer(journal, &std::fclose);
    char line[8192];
    while (std::fgets(line, sizeof line, journal)) {
        std::string name(line);
        if (!name.empty() && name.back() == '\n') name.pop_back();
        if (name.empty()) continue;
        const fs::path target = folder / name, previous = staging / "previous" / name,
                       staged = staging / "files" / name;
        if (exists_no_follow(previous))
            ::rename(previous.c_str(), target.c_str());
        else if (!exists_no_follow(staged))
            ::unlink(target.c_str());
    }
}

// Under the folder's lock: staging folders whose owner is gone (no lock on them) and old temporaries go.
void recover_abandoned(const fs::path& folder) {
    std::error_code ec;
    std::vector<fs::path> abandoned, temporaries;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.starts_with(kStagingPrefix))
            abandoned.push_back(it->path());
        else if (is_old_temporary(name) && it->is_regular_file(ec))
            temporaries.push_back(it->path());
    }
    for (const fs::path& staging : abandoned) {
        const Descriptor fd = open_folder(staging);
        if (!fd || ::flock(fd.get(), LOCK_EX | LOCK_NB) != 0) continue;  // its owner is alive
        roll_back_abandoned(folder, staging);
        fs::remove_all(staging, ec);
    }
    for (const fs::path& t : temporaries) fs::remove(t, ec);
}

// The folder's lock: an exclusive flock on the output folder itself, held while the object lives.
Descriptor lock_folder(const fs::path& folder) {
    Descriptor fd = open_folder(folder);
    if (!fd) fail("open the output folder", folder, errno);
    while (::flock(fd.get(), LOCK_EX) != 0)
        if (errno != EINTR) fail("lock the output folder", folder, errno);
    return fd;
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
    fs::path path;                             // <folder>/.equibal-staging-<random>
    Descriptor lock;                           // held while this transaction lives: the staging folder is in use
    std::vector<fs::path> made_folders;        // the output folder and its parents, where this transaction made them
    std::vector<std::string> made_subfolders;  // inside the staging folder's files/, already made
};

OutputTransaction::OutputTransaction(fs::path folder) : folder_(std::move(folder)) {
    if (folder_.empty()) throw OutputError("the output folder must not be empty");
}

OutputTransaction::~OutputTransaction() {
    if (!staging_) return;
    std::error_code ignored;
    if (!committed_) fs::remove_all(staging_->path, ignored);
    staging_->lock.reset();
    if (!committed_) remove_made_folders(staging_->made_folders);
}

void OutputTransaction::ensure_staging() {
    if (staging_) return;
    auto staging = std::make_unique<Staging>();
    // A concurrent run that fails may remove a folder it made between our mkdir and our lock: try again.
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
            if (attempt < 20) continue;
            throw OutputError(fmt::format("cannot lock the output folder {}: it keeps being replaced",
                                          escaped_path(folder_.string())));
        }
        // Made and locked under the folder's lock, so that no other run can take it for abandoned meanwhile.
        recover_abandoned(folder_);
        staging->path = folder_ / random_name();
        if (::mkdir(staging->path.c_str(), 0700) != 0) fail("create the staging folder", staging->path, errno);
        staging->lock = open_folder(staging->path);
        if (!staging->lock || ::flock(staging->lock.get(), LOCK_EX | LOCK_NB) != 0 ||
            ::mkdir((staging->path / "files").c_str(), 0700) != 0) {
            const int error = errno;
            std::error_code ignored;
            fs::remove_all(staging->path, ignored);
            fail("create the staging folder", staging->path, error);
        }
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

void OutputTransaction::commit() {
    if (committed_) throw std::logic_error("OutputTransaction::commit twice");
    if (names_.empty()) {
        committed_ = true;
        return;
    }
    const DeferSignals defer;
    const Descriptor folder_lock = lock_folder(folder_);
    recover_abandoned(folder_);  // another run's half-done commit is undone before ours

    const fs::path files = staging_->path / "files", previous = staging_->path / "previous";
    std::vector<fs::path> made_subfolders;
    std::vector<char> had_previous(names_.size(), 0);
    std::size_t renamed = 0;
    // Puts the folder back as it was: old files renamed back, new ones removed, subfolders we made removed.
    auto undo = [&] {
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
        for (std::size_t k = 0; k < names_.size(); ++k) {
            const fs::path target = folder_ / names_[k];
            make_parents(folder_, names_[k], &made_subfolders);
            if (is_folder_no_follow(target))
                throw OutputError(
                    fmt::format("cannot write {}: a folder of that name is in the way", escaped_path(target.string())));
            if (!exists_no_follow(target)) continue;
            make_parents(previous, names_[k], nullptr);
            if (::linkat(AT_FDCWD, target.c_str(), AT_FDCWD, (previous / names_[k]).c_str(), 0) != 0)
                fail("replace", target, errno);
            had_previous[k] = 1;
        }
        // The journal lets the next run undo this commit if the process is killed during the renames.
        std::string journal;
        for (const std::string& name : names_) journal += name + "\n";
        write_file(staging_->path / "journal.new", journal);
        if (::rename((staging_->path / "journal.new").c_str(), (staging_->path / "journal").c_str()) != 0)
            fail("write", staging_->path / "journal", errno);
        for (; renamed < names_.size(); ++renamed) {
            const fs::path target = folder_ / names_[renamed];
            if (::rename((files / names_[renamed]).c_str(), target.c_str()) != 0) fail("replace", target, errno);
        }
    } catch (...) {
        undo();
        ::unlink((staging_->path / "journal").c_str());  // undone: nothing for a later run to roll back
        throw;
    }
    // The commit point: without its journal, a staging folder left by a process killed now is only removed.
    ::unlink((staging_->path / "journal").c_str());
    committed_ = true;
    std::error_code ignored;
    fs::remove_all(staging_->path, ignored);
}

}  // namespace equibal::io
