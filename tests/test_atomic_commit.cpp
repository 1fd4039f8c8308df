// Issue 21, part 5: the switch from a folder's earlier files to a run's new ones is one step to any reader.
// Writers commit generations of files in a loop and are killed with SIGKILL at random moments, stretched over
// the commit by EQUIBAL_TEST_COMMIT_PAUSE_US; a reader that is not equibal (no lock, no equibal code: it
// opens the folder, lists it and reads every file) must find every generation whole, after each kill and
// while the writers run. The file-by-file commit (the fallback) is the control: the same reader must see its
// mix, which shows that the reader can see one.
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>
#include <set>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <catch2/catch.hpp>

#include "io/results.hpp"
#include "render/animation/animation.hpp"
#include "report_support.hpp"

namespace fs = std::filesystem;
using equibal::io::OutputFile;

namespace {

const std::vector<std::string> kTopFiles = {"results.json", "curves.csv", "report.html", "fig3.pdf"};

// Even generations write 8 frames, odd ones 5: the frames an odd one finds from an even one are stale and go
// in its commit (OutputTransaction::remove_stale).
int frame_count(int stamp) { return stamp % 2 == 0 ? 8 : 5; }

// Every file of generation `stamp` holds its stamp.
std::vector<OutputFile> generation(int stamp) {
    std::vector<OutputFile> files;
    for (const std::string& name : kTopFiles) files.push_back({name, std::to_string(stamp)});
    for (int k = 0; k < frame_count(stamp); ++k) files.push_back({equibal::render::frame_file_name(k), std::to_string(stamp)});
    return files;
}

std::string read_at(int folder, const std::string& name, bool& vanished) {
    const int fd = ::openat(folder, name.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
        vanished = true;
        return {};
    }
    std::string text;
    char buffer[256];
    for (ssize_t n; (n = ::read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, static_cast<std::size_t>(n));
    ::close(fd);
    return text;
}

std::vector<std::string> list(int folder) {
    std::vector<std::string> names;
    const int copy = ::dup(folder);
    DIR* dir = ::fdopendir(copy);
    if (dir == nullptr) return names;
    while (const dirent* e = ::readdir(dir))
        if (std::string_view(e->d_name).starts_with("frame_")) names.emplace_back(e->d_name);
    ::closedir(dir);
    return names;
}

// What a plain reader sees in `folder`: it opens the folder, then reads every file through that descriptor.
struct Look {
    bool valid = false;  // the path still named the folder read when the reading was done
    bool whole = false;  // one generation's files, all of them (its frame count)
    std::set<std::string> stamps;
};

Look look(const fs::path& folder) {
    Look look;
    const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return look;
    bool vanished = false;
    for (const std::string& name : kTopFiles) look.stamps.insert(read_at(fd, name, vanished));
    const int frames = ::openat(fd, "frames", O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    int count = 0;
    if (frames >= 0) {
        for (const std::string& name : list(frames)) {
            look.stamps.insert(read_at(frames, name, vanished));
            ++count;
        }
        ::close(frames);
    }
    // A folder exchanged away while it was read is being removed file by file: that reading is not a look at
    // the folder's path. One that is still there was the folder the whole time.
    struct stat read {}, now{};
    look.valid = ::fstat(fd, &read) == 0 && ::stat(folder.c_str(), &now) == 0 && read.st_ino == now.st_ino;
    ::close(fd);
    look.whole = !vanished && look.stamps.size() == 1 && count == frame_count(std::atoi(look.stamps.begin()->c_str()));
    return look;
}

bool has_entry_starting(const fs::path& folder, std::string_view prefix) {
    for (const auto& e : fs::directory_iterator(folder))
        if (e.path().filename().string().starts_with(prefix)) return true;
    return false;
}

// Killed during its commit: a journal in a staging folder of the folder, or a generation beside it.
bool killed_in_commit(const fs::path& folder) {
    for (const auto& e : fs::directory_iterator(folder))
        if (e.path().filename().string().starts_with(".equibal-staging-") && fs::exists(e.path() / "journal"))
            return true;
    return has_entry_starting(folder.parent_path(), ".equibal-next-");
}

struct KillResult {
    int kills = 0, in_commit = 0, not_whole = 0, user_folder_beside = 0;
    int reader_looks = 0, reader_mixed = 0;
};

// Writers of generation after generation into `folder`, each killed at a random moment, until `wanted` kills
// fell in a commit (or `stop_at_first_mix`: until the first kill that left a mix); a reader process looks
// meanwhile. `fallback`: the file-by-file commit.
KillResult kill_commits(const fs::path& folder, int wanted, bool fallback, bool stop_at_first_mix) {
    ::setenv("EQUIBAL_TEST_COMMIT_PAUSE_US", "3000", 1);
    ::setenv("EQUIBAL_TEST_COMMIT_FALLBACK", fallback ? "1" : "0", 1);
    const fs::path scratch = folder.parent_path().parent_path(), stop = scratch / "stop", counts = scratch / "counts";
    const pid_t test = ::getpid(), reader = fork();
    REQUIRE(reader >= 0);
    if (reader == 0) {
        int looks = 0, mixed = 0;
        while (::access(stop.c_str(), F_OK) != 0 && ::getppid() == test) {  // or the test stopped on a failure
            const Look l = look(folder);
            if (!l.valid) continue;
            ++looks;
            if (!l.whole) ++mixed;
        }
        equibal::test::write_bytes(counts, fmt::format("{} {}", looks, mixed));
        std::_Exit(0);
    }
    KillResult result;
    std::mt19937 random(21);
    // The pauses after the journal is written: one after each rename or removal file by file, five for the
    // exchange (moves, the generation beside the folder, the exchange, the earlier one removed, the journal).
    const int pauses = fallback ? static_cast<int>(generation(0).size()) + 4 : 5;
    std::uniform_int_distribution<int> delay_us(0, pauses * 3000);
    const auto wait_until = [&](bool in_commit) {
        for (int k = 0; k < 20000 && killed_in_commit(folder) != in_commit; ++k) ::usleep(100);
    };
    for (int stamp = 1; result.in_commit < wanted && result.kills < 3 * wanted; ++stamp) {
        const pid_t writer = fork();
        REQUIRE(writer >= 0);
        if (writer == 0) {
            for (int k = 0;; ++k)
                equibal::io::write_files(folder, generation(2 * stamp + k % 2),
                                         {{"frames", equibal::render::is_frame_file_name}});
        }
        // What the last one left is recovered, then this one's commit begins: a random moment of it.
        wait_until(false);
        wait_until(true);
        ::usleep(static_cast<useconds_t>(delay_us(random)));
        ::kill(writer, SIGKILL);
        REQUIRE(::waitpid(writer, nullptr, 0) == writer);
        ++result.kills;
        const bool in_commit = killed_in_commit(folder);
        result.in_commit += in_commit;
        const Look after = look(folder);
        if (!after.whole) ++result.not_whole;
        // A kill between moving the user's folder into the next generation and the exchange leaves it there
        // until the next run puts it back.
        if (!fs::exists(folder / "data" / "keep.txt")) ++result.user_folder_beside;
        CHECK(equibal::test::read_bytes(folder / "notes.txt") == "the user's notes\n");
        CHECK(equibal::test::read_bytes(folder / "frames" / "notes.txt") == "the user's frame notes\n");
        if (stop_at_first_mix && !after.whole) break;
    }
    equibal::test::write_bytes(stop, "");
    REQUIRE(::waitpid(reader, nullptr, 0) == reader);
    std::istringstream(equibal::test::read_bytes(counts)) >> result.reader_looks >> result.reader_mixed;
    ::unsetenv("EQUIBAL_TEST_COMMIT_PAUSE_US");
    ::unsetenv("EQUIBAL_TEST_COMMIT_FALLBACK");
    return result;
}

struct Folder {
    Folder() {
        std::random_device device;
        root = fs::temp_directory_path() / fmt::format("equibal-test-atomic-{:08x}{:08x}", device(), device());
        fs::create_directories(root / "work" / "F" / "data");
        fs::create_directories(root / "work" / "F" / "frames");
        equibal::test::write_bytes(path() / "notes.txt", "the user's notes\n");
        equibal::test::write_bytes(path() / "data" / "keep.txt", "the user's data\n");
        equibal::test::write_bytes(path() / "frames" / "notes.txt", "the user's frame notes\n");
        equibal::io::write_files(path(), generation(0));
    }
    ~Folder() {
        std::error_code ignored;
        fs::remove_all(root, ignored);
    }
    fs::path path() const { return root / "work" / "F"; }
    fs::path root;
};

}  // namespace

TEST_CASE("kill -9 at the commit leaves every folder all-old or all-new to a reader that is not equibal",
          "[robust][output][atomic]") {
    const Folder box;
    const KillResult r = kill_commits(box.path(), 30, false, false);
    INFO(r.kills << " kills, " << r.in_commit << " in the commit, " << r.not_whole << " not whole after the kill; "
                 << r.reader_looks << " looks by the reader, " << r.reader_mixed << " mixed; the user's folder beside "
                 << r.user_folder_beside << " times");
    WARN(fmt::format("exchange: {} kills, {} in the commit, {} left a mix, {} left the user's folder in the next "
                     "generation; the reader looked {} times, saw {} mixes",
                     r.kills, r.in_commit, r.not_whole, r.user_folder_beside, r.reader_looks, r.reader_mixed));
    CHECK(r.in_commit >= 30);
    CHECK(r.not_whole == 0);
    CHECK(r.reader_looks > 100);
    CHECK(r.reader_mixed == 0);

    // The next run puts back what a killed one left: the user's folder, no generation beside the folder, no
    // staging folder in it.
    equibal::io::write_files(box.path(), generation(1001), {{"frames", equibal::render::is_frame_file_name}});
    CHECK(look(box.path()).whole);
    CHECK(equibal::test::read_bytes(box.path() / "data" / "keep.txt") == "the user's data\n");
    CHECK_FALSE(has_entry_starting(box.path().parent_path(), ".equibal-next-"));
    CHECK_FALSE(has_entry_starting(box.path(), ".equibal-staging-"));
    CHECK(std::distance(fs::directory_iterator(box.path().parent_path()), fs::directory_iterator()) == 1);
}

TEST_CASE("the same reader sees the mix that a file-by-file commit leaves (the fallback, the control)",
          "[robust][output][atomic]") {
    const Folder box;
    const KillResult r = kill_commits(box.path(), 30, true, true);
    WARN(fmt::format("file by file: {} kills, {} in the commit, {} left a mix; the reader looked {} times, saw {} "
                     "mixes",
                     r.kills, r.in_commit, r.not_whole, r.reader_looks, r.reader_mixed));
    CHECK(r.not_whole >= 1);
    CHECK(r.reader_mixed >= 1);
    // Rolled back by the next run from its journal, as before issue 21.
    equibal::io::write_files(box.path(), generation(1001), {{"frames", equibal::render::is_frame_file_name}});
    CHECK(look(box.path()).whole);
    CHECK_FALSE(has_entry_starting(box.path(), ".equibal-staging-"));
}

namespace {

struct stat stat_of(const fs::path& path) {
    struct stat s {};
    REQUIRE(::lstat(path.c_str(), &s) == 0);
    return s;
}

}  // namespace

TEST_CASE("the exchanged folder keeps the user's files, folders and the folder's mode", "[robust][output][atomic]") {
    const Folder box;
    REQUIRE(::chmod(box.path().c_str(), 02750) == 0);
    const ino_t folder = stat_of(box.path()).st_ino, data = stat_of(box.path() / "data").st_ino,
                notes = stat_of(box.path() / "notes.txt").st_ino;
    equibal::io::write_files(box.path(), generation(1), {{"frames", equibal::render::is_frame_file_name}});
    CHECK(look(box.path()).whole);
    CHECK(stat_of(box.path()).st_ino != folder);  // exchanged, not renamed into file by file
    CHECK((stat_of(box.path()).st_mode & 07777) == 02750);
    CHECK(stat_of(box.path() / "data").st_ino == data);  // moved, not copied
    CHECK(stat_of(box.path() / "notes.txt").st_ino == notes);
    CHECK(equibal::test::read_bytes(box.path() / "frames" / "notes.txt") == "the user's frame notes\n");
    CHECK(std::distance(fs::directory_iterator(box.path().parent_path()), fs::directory_iterator()) == 1);
}

TEST_CASE("where the exchange is not possible the commit renames file by file", "[robust][output][atomic]") {
    const Folder box;
    SECTION("equibal works inside the folder") {
        const fs::path before = fs::current_path();
        fs::current_path(box.path());
        const ino_t folder = stat_of(".").st_ino;
        equibal::io::write_files(".", generation(1), {{"frames", equibal::render::is_frame_file_name}});
        CHECK(stat_of(box.path()).st_ino == folder);
        fs::current_path(before);
    }
    SECTION("the parent folder cannot be written (immutable)") {
        if (std::system(fmt::format("chattr +i '{}' 2>/dev/null", box.path().parent_path().string()).c_str()) != 0) {
            WARN("chattr +i is not available here: skipped");
            return;
        }
        const ino_t folder = stat_of(box.path()).st_ino;
        equibal::io::write_files(box.path(), generation(1), {{"frames", equibal::render::is_frame_file_name}});
        std::system(fmt::format("chattr -i '{}'", box.path().parent_path().string()).c_str());
        CHECK(stat_of(box.path()).st_ino == folder);
    }
    CHECK(look(box.path()).whole);
    CHECK(std::atoi(equibal::test::read_bytes(box.path() / "results.json").c_str()) == 1);
    CHECK(equibal::test::read_bytes(box.path() / "data" / "keep.txt") == "the user's data\n");
    CHECK_FALSE(has_entry_starting(box.path(), ".equibal-staging-"));
}

TEST_CASE("a file another process puts into the folder during the commit is in the new folder",
          "[robust][output][atomic]") {
    const Folder box;
    const pid_t writer = fork();
    REQUIRE(writer >= 0);
    if (writer == 0) {
        ::setenv("EQUIBAL_TEST_COMMIT_PAUSE_US", "200000", 1);
        try {
            equibal::io::write_files(box.path(), generation(1), {{"frames", equibal::render::is_frame_file_name}});
        } catch (...) {
            std::_Exit(3);
        }
        std::_Exit(0);
    }
    // The journal is written before the exchange, which comes at least two pauses later.
    while (!killed_in_commit(box.path())) ::usleep(1000);
    equibal::test::write_bytes(box.path() / "late.txt", "written during the commit\n");
    int status = 0;
    REQUIRE(::waitpid(writer, &status, 0) == writer);
    CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 0));
    CHECK(equibal::test::read_bytes(box.path() / "late.txt") == "written during the commit\n");
    CHECK(look(box.path()).whole);
}
