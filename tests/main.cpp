// Catch2's runner, compiled once and linked into both test executables, and a check of the test names.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <string>

// catch_discover_tests (Catch2 v2) reads the test names as a CMake list, so a name with a ';' becomes two
// CTest tests that match no test case, run nothing and pass. No name may contain one.
TEST_CASE("no test case's name contains a semicolon", "[tests]") {
    for (const Catch::TestCase& test : Catch::getRegistryHub().getTestCaseRegistry().getAllTests()) {
        INFO(test.name);
        CHECK(test.name.find(';') == std::string::npos);
    }
}
