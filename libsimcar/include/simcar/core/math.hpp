// Small numeric helpers shared by the force laws.
#pragma once

#include <cmath>

namespace simcar {

/// |(x, y)| = sqrt(x^2 + y^2), not std::hypot: hypot's guard against overflow and underflow of
/// the squares cost 8 % of a run in each law that called it, and no creepage or force here comes
/// near 1e154 (below 1e-154 the squares underflow to 0, where the quantities they measure are
/// zero to roundoff).
inline double magnitude(double x, double y) { return std::sqrt(x * x + y * y); }

}  // namespace simcar
