// Small numeric helpers shared by the force laws.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

namespace simcar {

/// |(x, y)| = sqrt(x^2 + y^2), not std::hypot: hypot's guard against overflow and underflow of
/// the squares cost 8 % of a run in each law that called it, and no creepage or force here comes
/// near 1e154 (below 1e-154 the squares underflow to 0, where the quantities they measure are
/// zero to roundoff).
inline double magnitude(double x, double y) { return std::sqrt(x * x + y * y); }

/// Cube root of x, within 3 ulp of std::cbrt (tested) at less than half its cost: the bit
/// pattern divided by three (the exponent's third, Kahan's initial guess, within 3.2 %), two
/// of Halley's steps y (y^3 + 2x)/(2y^3 + x) (cubic convergence: 4e-5, then 6e-14) and a
/// Newton step. For the profile law's load split (contact/law.cpp), whose cube roots were 9-14 %
/// of a run, and the approximate law's R^(2/3) (wheelrail/approximate.hpp), where std::cbrt and
/// its frexp and scalbn were a tenth of the default sample run. Outside the normal positive
/// doubles, std::cbrt.
inline double cube_root(double x) {
  if (!(x >= 2.2250738585072014e-308 && x <= 1.7976931348623157e308)) return std::cbrt(x);
  std::uint64_t i;
  std::memcpy(&i, &x, sizeof i);
  i = i / 3 + 0x2A9F7893782DA1CEull;
  double y;
  std::memcpy(&y, &i, sizeof y);
  for (int k = 0; k < 2; ++k) {
    const double y3 = y * y * y;
    y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
  }
  return y - (y * y * y - x) / (3.0 * y * y);
}

}  // namespace simcar
