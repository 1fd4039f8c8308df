#pragma once
// Approval tests: a text output compared with its approved copy in tests/approval/. Nothing here writes
// the approved file, EQUIBAL_APPROVE or not: on a difference the output goes to "<approved>.received"
// beside it and the test fails, until a person has looked at the difference and copied the received file
// over the approved one (README, "For developers"). A test that approved itself could not fail.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>

namespace equibal::test {

struct Approval {
    bool approved = false;                // the output equals the approved file
    std::filesystem::path approved_file;  // tests/approval/<name>
    std::filesystem::path received_file;  // <approved_file>.received, written when they differ
    std::string message() const {
        return "the output differs from " + approved_file.string() + "; it is in " + received_file.string() +
               ". Diff them; if the change is intended, approve it by hand: cp '" + received_file.string() + "' '" +
               approved_file.string() + "'";
    }
};

inline Approval check_approval(const std::string& output, const std::filesystem::path& approved_file) {
    Approval a;
    a.approved_file = approved_file;
    a.received_file = approved_file.string() + ".received";
    std::ifstream in(approved_file, std::ios::binary);
    std::ostringstream expected;
    expected << in.rdbuf();
    a.approved = in.is_open() && expected.str() == output;
    std::error_code ignored;
    if (a.approved)
        std::filesystem::remove(a.received_file, ignored);  // a stale one from an earlier difference
    else
        std::ofstream(a.received_file, std::ios::binary) << output;
    return a;
}

}  // namespace equibal::test
