#pragma once
// Every mechanism file in examples/, solved once per test binary. A test that loops over these runs on
// every linkage the project ships, and on a new one (a six-bar, say) as soon as its file is in examples/,
// with no new test code.
#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "core/balance.hpp"
#include "core/describe.hpp"
#include "io/mechanism_file.hpp"

namespace equibal::test {

struct SolvedExample {
    std::string file;  // "four_bar.toml"
    Solution solution;
};

inline const std::vector<SolvedExample>& solved_examples() {
    static const std::vector<SolvedExample> examples = [] {
        std::vector<std::filesystem::path> files;
        for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(EQUIBAL_SOURCE_DIR) / "examples"))
            if (entry.path().extension() == ".toml") files.push_back(entry.path());
        std::sort(files.begin(), files.end());
        std::vector<SolvedExample> out;
        for (const auto& path : files) {
            const Problem problem = io::read_problem(path);
            const PreparedProblem prepared = prepare(problem);
            out.push_back({path.filename().string(), describe(prepared, balance(prepared, problem.settings.nu))});
        }
        return out;
    }();
    return examples;
}

}  // namespace equibal::test
