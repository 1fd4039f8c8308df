#include "solution.hpp"

#include <stdexcept>

namespace equibal {

namespace {

template <class Items>
int index_of(const Items& items, const std::string& name, const char* what) {
    for (std::size_t i = 0; i < items.size(); ++i)
        if (items[i].name == name) return static_cast<int>(i);
    throw std::out_of_range(std::string("the solution has no ") + what + " named " + name);
}

}  // namespace

int Solution::link_index(const std::string& name) const { return index_of(links, name, "link"); }
int Solution::point_index(const std::string& name) const { return index_of(points, name, "point"); }
int Solution::joint_index(const std::string& name) const { return index_of(joints, name, "joint"); }

bool Solution::is_ground_pivot(const NamedPoint& p) const {
    if (!p.fixed) return false;
    for (const Link& link : links)
        for (const std::string& joint : link.joints)
            if (joint == p.name) return true;
    return false;
}

}  // namespace equibal
