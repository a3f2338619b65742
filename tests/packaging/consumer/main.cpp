// Uses the installed headers and library: the Nadal force at the report's static load, and a
// short run of the default scenario through the installed model and integrators, watched by an
// observer. Built twice by the packaging test, the second time for AVX2 and FMA (as
// -march=native builds on a recent x86-64): the structs the library fills and reads (RunOptions,
// RunResult, the samples, all holding fixed-size Eigen objects) must have the same layout on
// both sides, so the observer sees every step and the last state it sees is the run's final state.
#include <cmath>
#include <cstdio>

#include "simcar/run/run.hpp"
#include "simcar/simcar.hpp"

int main() {
  const double nadal = simcar::wheelrail::nadal_ratio(0.375, simcar::units::deg_to_rad(67.0)) * 32868.0;
  const auto s = simcar::load_scenario("", {"track.perturbed_rail_lengths=1", "track.lead_in_rail_lengths=1"});
  simcar::RunOptions options;
  long samples = 0;
  simcar::model::State last = simcar::model::State::Zero();
  options.observer = [&](const simcar::integrate::Sample& sample, const auto&) {
    ++samples;
    last = sample.state;
  };
  const auto r = simcar::run_scenario(s, options);
  std::printf("simcar %s: Nadal force %.0f lb; short sample run peak lead outer force %.0f lb, %ld samples observed "
              "over %ld steps, final body lateral %.6g in (last observed %.6g)\n",
              simcar::version_string(), nadal, r.peak_axle1_left_force_lbf, samples, static_cast<long>(r.stats.steps),
              r.final_state[0], last[0]);
  const bool ok = std::fabs(nadal - 34568.0) < 1.0 && r.peak_axle1_left_force_lbf > 1000.0 &&
                  samples > r.stats.steps && r.final_state.allFinite() && r.final_state == last &&
                  r.final_state.norm() > 0.0;
  return ok ? 0 : 1;
}
