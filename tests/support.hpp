#pragma once
// Shared test helpers: an element-wise closeness matcher for Eigen values, and what a test does when this
// machine lacks something it needs (a GL backend, ffprobe, chromium).
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <catch2/catch.hpp>

namespace equibal::test {

// |actual - expected| <= atol + rtol |expected|, element by element.
template <class Derived>
class AllCloseMatcher : public Catch::MatcherBase<Derived> {
public:
    AllCloseMatcher(const Derived& expected, double atol, double rtol) : expected_(expected), atol_(atol), rtol_(rtol) {}
    bool match(const Derived& actual) const override {
        if (actual.rows() != expected_.rows() || actual.cols() != expected_.cols()) return false;
        for (Eigen::Index i = 0; i < actual.size(); ++i) {
            const double a = actual.data()[i], e = expected_.data()[i];
            if (!(std::abs(a - e) <= atol_ + rtol_ * std::abs(e))) return false;
        }
        return true;
    }
    std::string describe() const override {
        std::ostringstream out;
        out << "is close (atol " << atol_ << ", rtol " << rtol_ << ") to\n" << expected_;
        return out.str();
    }

private:
    Derived expected_;
    double atol_, rtol_;
};

template <class Derived>
AllCloseMatcher<typename Derived::PlainObject> AllClose(const Eigen::MatrixBase<Derived>& expected, double atol,
                                                        double rtol = 0.0) {
    return {expected.eval(), atol, rtol};
}

// Whether this is CI: CI=true, as .ci/run and most CI services set it.
inline bool in_ci() {
    const char* ci = std::getenv("CI");
    return ci != nullptr && std::string_view(ci) == "true";
}

}  // namespace equibal::test

// Ends the test case when this machine lacks what it needs (`reason`: what is missing and how to get it).
// Under CI=true, where everything must be installed, that fails the test. Elsewhere the test says
// "EQUIBAL-SKIPPED: <reason>", which CTest then reports as skipped (SKIP_REGULAR_EXPRESSION in
// CMakeLists.txt), so that a missing backend is never a silent pass. Use in a TEST_CASE's own body.
#define EQUIBAL_SKIP(reason)                                                               \
    do {                                                                                   \
        if (::equibal::test::in_ci()) FAIL("missing under CI=true: " << reason);          \
        WARN("EQUIBAL-SKIPPED: " << reason);                                               \
        return;                                                                            \
    } while (false)
