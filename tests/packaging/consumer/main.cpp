// Uses the installed headers and library: the Nadal force at the report's static load, and a
// short run of the default scenario through the installed model and integrators.
#include <cmath>
#include <cstdio>

#include "simcar/run/run.hpp"
#include "simcar/simcar.hpp"

int main() {
  const double nadal = simcar::wheelrail::nadal_ratio(0.375, simcar::units::deg_to_rad(67.0)) * 32868.0;
  const auto s = simcar::load_scenario("", {"track.perturbed_rail_lengths=1", "track.lead_in_rail_lengths=1"});
  const auto r = simcar::run_scenario(s, {});
  std::printf("simcar %s: Nadal force %.0f lb; short sample run peak lead outer force %.0f lb\n",
              simcar::version_string(), nadal, r.peak_axle1_left_force_lbf);
  return std::fabs(nadal - 34568.0) < 1.0 && r.peak_axle1_left_force_lbf > 1000.0 ? 0 : 1;
}
