// The approval helper itself: it never approves, with or without EQUIBAL_APPROVE. A difference writes
// <approved>.received beside the approved file, leaves the approved file as it was and is reported as not
// approved; equal output is approved and removes a stale .received file.
#include <cstdlib>
#include <filesystem>

#include <catch2/catch.hpp>

#include "approval.hpp"
#include "report_support.hpp"

namespace fs = std::filesystem;
using equibal::test::check_approval;
using equibal::test::read_bytes;
using equibal::test::write_bytes;

TEST_CASE("approval: a difference is never approved, EQUIBAL_APPROVE or not", "[approval]") {
    const equibal::test::ScratchFolder folder("approval");
    const fs::path approved = folder.path() / "page.html";
    write_bytes(approved, "approved text\n");
    for (const bool approve_set : {false, true}) {
        INFO("EQUIBAL_APPROVE set: " << approve_set);
        if (approve_set)
            ::setenv("EQUIBAL_APPROVE", "1", 1);
        else
            ::unsetenv("EQUIBAL_APPROVE");
        const equibal::test::Approval a = check_approval("new text\n", approved);
        CHECK_FALSE(a.approved);
        CHECK(a.received_file == folder.path() / "page.html.received");
        CHECK(read_bytes(a.received_file) == "new text\n");
        CHECK(read_bytes(approved) == "approved text\n");
        CHECK(a.message().find("cp '" + a.received_file.string() + "' '" + approved.string() + "'") !=
              std::string::npos);
    }
    ::unsetenv("EQUIBAL_APPROVE");
    // Once the person has copied it over, the same output is approved and the received file goes away.
    fs::copy_file(folder.path() / "page.html.received", approved, fs::copy_options::overwrite_existing);
    const equibal::test::Approval a = check_approval("new text\n", approved);
    CHECK(a.approved);
    CHECK_FALSE(fs::exists(a.received_file));
    // A missing approved file approves nothing, not even empty output.
    CHECK_FALSE(check_approval("", folder.path() / "absent.html").approved);
}
