#pragma once
// Whether an off-screen GL backend starts on this machine, for the tests that draw with it: they skip (or,
// under CI=true, fail) with the backend's own reason when it does not, instead of passing without a check.
#include <map>
#include <optional>
#include <string>

#include "render/animation/gl/context.hpp"
#include "support.hpp"

namespace equibal::test {

// Why `backend` cannot start here, or nullopt when it can; asked once per backend and test binary.
inline std::optional<std::string> gl_missing(render::gl::Backend backend) {
    static std::map<render::gl::Backend, std::optional<std::string>> known;
    const auto found = known.find(backend);
    if (found != known.end()) return found->second;
    std::optional<std::string> reason;
    try {
        render::gl::open_context(backend);
    } catch (const render::gl::ContextError& e) {
        reason = std::string(e.what()) + " (bash .ci/install installs Mesa's EGL and OSMesa)";
    }
    known[backend] = reason;
    return reason;
}

}  // namespace equibal::test

// Ends the test case (a skip, or a failure under CI=true) when `backend` cannot start here.
#define EQUIBAL_REQUIRE_GL(backend)                                                   \
    do {                                                                              \
        if (const auto gl_missing_ = ::equibal::test::gl_missing(backend)) EQUIBAL_SKIP(*gl_missing_); \
    } while (false)
