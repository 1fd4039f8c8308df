#include "mechanism.hpp"

#include <numbers>

namespace equibal {

double Mechanism::omega() const { return speed_rpm * 2.0 * std::numbers::pi / 60.0; }

double Mechanism::total_mass() const { return crank_mass + coupler_mass + slider_mass; }

Vector2d Mechanism::slide_unit() const { return slider_line_direction.normalized(); }

std::array<DesignedLink, kDesignedLinks> designed_links(const Mechanism& m) {
    return {DesignedLink{kCrankBlock, m.crank_mass, m.crank_length},
            DesignedLink{kCouplerBlock, m.coupler_mass, m.coupler_length}};
}

}  // namespace equibal
