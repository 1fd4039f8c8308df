#pragma once
// Shared test helpers: an element-wise closeness matcher for Eigen values.
#include <cmath>
#include <sstream>
#include <string>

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

}  // namespace equibal::test
