// Uses the installed headers and library: exits 0 when the Nadal force at the report's
// static load comes out as 34,568 lb.
#include <cmath>
#include <cstdio>

#include "simcar/simcar.hpp"

int main() {
  const double nadal = simcar::wheelrail::nadal_ratio(0.375, simcar::units::deg_to_rad(67.0)) * 32868.0;
  std::printf("simcar %s: Nadal force %.0f lb\n", simcar::version_string(), nadal);
  return std::fabs(nadal - 34568.0) < 1.0 ? 0 : 1;
}
