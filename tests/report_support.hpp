#pragma once
// Helpers for the report tests: a scratch folder, running a program and reading what it printed, the
// paper's case solved in-process, and a folder's files with their bytes (to show nothing changed).
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <pango/pango.h>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"

namespace equibal::test {

namespace fs = std::filesystem;

inline std::string read_bytes(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

inline void write_bytes(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

struct ProgramRun {
    int exit_code;
    std::string out, err;
};

// A folder under the temporary directory, removed with everything in it at the end of the test.
class ScratchFolder {
public:
    explicit ScratchFolder(const std::string& tag) {
        std::random_device device;
        root_ = fs::temp_directory_path() /
                ("equibal-test-" + tag + "-" + std::to_string(device()) + std::to_string(device()));
        fs::create_directories(root_);
    }
    ~ScratchFolder() {
        std::error_code ignored;
        fs::remove_all(root_, ignored);
    }
    ScratchFolder(const ScratchFolder&) = delete;
    ScratchFolder& operator=(const ScratchFolder&) = delete;
    const fs::path& path() const { return root_; }

    // Runs a shell command line in this folder; stdout and stderr are captured.
    ProgramRun shell(const std::string& command_line) const {
        const fs::path out = root_ / ".stdout", err = root_ / ".stderr";
        const std::string command = "cd '" + root_.string() + "' && " + command_line + " > '" + out.string() +
                                    "' 2> '" + err.string() + "' < /dev/null";
        const int status = std::system(command.c_str());
        ProgramRun r{status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + status, read_bytes(out),
                     read_bytes(err)};
        std::error_code ignored;
        fs::remove(out, ignored);
        fs::remove(err, ignored);
        return r;
    }
    ProgramRun equibal(const std::string& arguments) const { return shell("'" EQUIBAL_EXECUTABLE "' " + arguments); }

private:
    fs::path root_;
};

// Whether `program` is on the PATH.
inline bool on_path(const std::string& program) {
    const std::string command = "command -v '" + program + "' > /dev/null 2>&1";
    return std::system(command.c_str()) == 0;
}

// Every file under `folder` (recursively) with its bytes: equal snapshots mean nothing changed.
inline std::map<std::string, std::string> snapshot(const fs::path& folder) {
    std::map<std::string, std::string> files;
    if (!fs::exists(folder)) return files;
    for (const auto& entry : fs::recursive_directory_iterator(folder))
        if (entry.is_regular_file()) files[fs::relative(entry.path(), folder).string()] = read_bytes(entry.path());
    return files;
}

// The paper's case, solved once per test binary.
struct PaperCase {
    Problem problem;
    Solution solution;
    std::vector<ParetoPoint> front;
};
inline const PaperCase& paper_case() {
    static const PaperCase c = [] {
        PaperCase p;
        p.problem = io::paper_problem();
        const PreparedProblem prepared = prepare(p.problem);
        p.solution = describe(prepared, balance(prepared, p.problem.settings.nu));
        p.front = pareto_front(prepared, 11);
        return p;
    }();
    return c;
}

// One full `equibal run` of the paper's case (the animation included) into <scratch>/out, made once per
// test binary and shared by the tests that read its files.
struct PaperRun {
    ScratchFolder folder{"run"};
    ProgramRun result;
    fs::path out() const { return folder.path() / "out"; }
};
inline const PaperRun& paper_run() {
    static PaperRun run;  // its folder is removed when the test binary exits
    static const bool made = [] {
        run.result = run.folder.equibal("run --out out");
        return true;
    }();
    (void)made;
    return run;
}

// The text of a line of Pango markup, its tags and entities resolved.
inline std::string plain_of_markup(const std::string& markup) {
    char* text = nullptr;
    GError* error = nullptr;
    const bool ok = pango_parse_markup(markup.c_str(), -1, 0, nullptr, &text, nullptr, &error);
    std::string out = ok && text != nullptr ? text : "<unparsable: " + std::string(error ? error->message : "?") + ">";
    g_free(text);
    if (error != nullptr) g_error_free(error);
    return out;
}

inline std::size_t count(const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
    return n;
}

}  // namespace equibal::test
