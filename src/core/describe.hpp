#pragma once
// describe(): the one function that turns a solved problem into the description every output reads
// (solution.hpp). It lives in core because only core knows the linkage's topology and coordinates.
#include "balance.hpp"
#include "solution.hpp"

namespace equibal {

// The prepared problem and its balancing result as a Solution: geometry (joint positions, the point masses
// of every link, the whole mechanism's centre of mass) and every load, for the initial and the balanced design.
Solution describe(const PreparedProblem& prepared, const BalancingResult& result);

}  // namespace equibal
