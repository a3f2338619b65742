// The cost of integrating the vehicle: one model evaluation, one step of each integrator,
// whole sample runs at matched accuracy, the same against speed (App. B.4.2's claim that the
// full model's cost climbs as speed falls and state reduction's does not), and the
// throughput of a batch of runs on 1 and 2 threads.
//
// The default run (BM_SampleRunDefault, BM_Speed/default) is the scenario's own settings
// (reduced-newton at its adaptive step, dt_s = 0); BM_SampleRunFixed the fixed step of 0.5 ms.
//
// Matched accuracy: each integrator at the largest step (loosest tolerance) that keeps the
// sample run's peak lead outer wheel lateral force within 1 % of its model's reference. The
// two models differ physically (docs/vehicle.md: truck inertia at the flange strikes), so each
// has its own reference: `full` at rtol 1e-10, the reduced model by `reduced-newton` at
// dt = 0.1 ms. The search runs once, before the timings, and is printed.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <cstdio>
#include <vector>

#include "simcar/integrate/steady.hpp"
#include "simcar/run/batch.hpp"

namespace {

using namespace simcar;

simcar::Scenario sample(double speed_mph = 15.0) {
  simcar::Scenario s = simcar::load_scenario("", {});
  s.speed_mph = speed_mph;
  s.track.balance_speed_mph = speed_mph;
  return s;
}

double peak(simcar::Scenario s, const std::string& integrator, double dt, double rtol = 1e-7) {
  s.integrator = simcar::parse_choice<simcar::integrate::Integrator>("integrator", integrator);
  s.dt_s = dt;
  if (integrator == "full") {
    s.full_relative_tolerance = rtol;
    s.full_absolute_tolerance = rtol * 1e-2;
  }
  return simcar::run_scenario(s, {}).peak_axle1_left_force_lbf;
}

struct Matched {
  double reduced_reference = 0, full_reference = 0;
  double newton_dt = 0, newton_error = 0;
  double lagged_dt = 0, lagged_error = 0;
  bool lagged_met = false;
  double full_rtol = 0, full_error = 0;
};

const Matched& matched() {
  static const Matched m = [] {
    Matched r;
    const simcar::Scenario s = sample();
    r.reduced_reference = peak(s, "reduced-newton", 1e-4);
    r.full_reference = peak(s, "full", 1e-3, 1e-10);
    for (double dt : {2e-2, 1e-2, 5e-3, 4e-3, 3e-3, 2.5e-3, 2e-3, 1.5e-3, 1e-3, 7.5e-4, 5e-4}) {
      const double e = std::fabs(peak(s, "reduced-newton", dt) / r.reduced_reference - 1.0);
      if (e <= 0.01) {
        r.newton_dt = dt;
        r.newton_error = e;
        break;
      }
    }
    for (double dt = 5e-4; dt >= 2.4e-5; dt *= 0.5) {
      double e = std::numeric_limits<double>::infinity();
      try {
        e = std::fabs(peak(s, "reduced-lagged", dt) / r.reduced_reference - 1.0);
      } catch (const NumericalError&) {}
      r.lagged_dt = dt;
      r.lagged_error = e;
      if (e <= 0.01) {
        r.lagged_met = true;
        break;
      }
    }
    for (double rtol : {1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6, 1e-7}) {
      const double e = std::fabs(peak(s, "full", 1e-3, rtol) / r.full_reference - 1.0);
      if (e <= 0.01) {
        r.full_rtol = rtol;
        r.full_error = e;
        break;
      }
    }
    std::printf(
        "matched accuracy (1 %% of each model's reference peak lead outer force):\n"
        "  reduced model reference %.1f lb (reduced-newton, dt 0.1 ms); full model %.1f lb (rtol 1e-10)\n"
        "  reduced-newton: dt %.3g ms (error %.2f %%)\n"
        "  reduced-lagged: %s dt %.3g ms (error %.2f %%)\n"
        "  full: rtol %.0e (error %.2f %%)\n",
        r.reduced_reference, r.full_reference, 1e3 * r.newton_dt, 100 * r.newton_error,
        r.lagged_met ? "met at" : "NOT met down to", 1e3 * r.lagged_dt, 100 * r.lagged_error, r.full_rtol,
        100 * r.full_error);
    return r;
  }();
  return m;
}

// "default": the scenario's own settings
simcar::Scenario at_matched(simcar::Scenario s, const std::string& integrator) {
  if (integrator == "default") return s;
  const Matched& m = matched();
  s.integrator = simcar::parse_choice<simcar::integrate::Integrator>("integrator", integrator);
  if (integrator == "reduced-newton") s.dt_s = m.newton_dt;
  if (integrator == "reduced-lagged") s.dt_s = m.lagged_dt;
  if (integrator == "full") {
    s.dt_s = 1e-3;
    s.full_relative_tolerance = m.full_rtol;
    s.full_absolute_tolerance = m.full_rtol * 1e-2;
  }
  return s;
}

// --- one evaluation and one step, from states recorded along the sample run -----------------

struct Recorded {
  std::vector<model::State> x;
  std::vector<model::InputVector> u;
};

const Recorded& recorded() {
  static const Recorded r = [] {
    Recorded rec;
    const simcar::Prepared p(sample());
    integrate::Settings set;
    set.dt = 1e-3;  // states recorded every 20 steps: 20 ms apart
    long k = 0;
    const integrate::SteadyState st = integrate::solve_steady(p.model, p.start_inputs());
    integrate::simulate(p.model, p.course(), set, p.geometry.length() / p.speed, st.x,
                        [&](const integrate::Sample& smp) {
                          if (k++ % 20 != 0) return;
                          rec.x.push_back(smp.state);
                          rec.u.push_back(integrate::input_vector(smp.inputs));
                        });
    return rec;
  }();
  return r;
}

void BM_ModelEvaluate(benchmark::State& state) {
  const simcar::Prepared p(sample());
  const Recorded& r = recorded();
  model::Data d;
  std::size_t i = 0;
  for (auto _ : state) {
    model::evaluate(p.model, r.x[i], r.u[i], d);
    benchmark::DoNotOptimize(d.acceleration);
    i = (i + 1) % r.x.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ModelEvaluate);

// the analytic Jacobian (model::jacobian: an evaluation, the elements' slopes, 24 calls of the
// wheel/rail law, the chain rule through the connections) at the same recorded states
void BM_ModelJacobian(benchmark::State& state) {
  const simcar::Prepared p(sample());
  const Recorded& r = recorded();
  model::Data d;
  model::StateMatrix J;
  std::size_t i = 0;
  for (auto _ : state) {
    model::jacobian(p.model, r.x[i], r.u[i], d, J);
    benchmark::DoNotOptimize(J.data());
    i = (i + 1) % r.x.size();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ModelJacobian);

// one step: a window of 20 steps of the integrator from a recorded state, per iteration
void BM_IntegratorStep(benchmark::State& state, const char* integrator) {
  const simcar::Scenario s = at_matched(sample(), integrator);
  const simcar::Prepared p(s);
  const Recorded& r = recorded();
  integrate::Settings set;
  set.method = integrate::integrator_from_string(integrator);
  set.dt = s.dt_s;
  set.relative_tolerance = s.full_relative_tolerance;
  set.absolute_tolerance = s.full_absolute_tolerance;
  const double window = 20 * (set.method == integrate::Integrator::full ? 1e-3 : s.dt_s);
  std::size_t i = 0;
  long steps = 0;
  for (auto _ : state) {
    // the recorded states are 20 ms apart along the run; start each window at one of them
    integrate::Course c = p.course();
    c.start = 0.02 * static_cast<double>(i) * p.speed;
    steps += integrate::simulate(p.model, c, set, window, r.x[i], [](const integrate::Sample&) {}).steps;
    i = (i + 1) % r.x.size();
  }
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_IntegratorStep, reduced_newton, "reduced-newton")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_IntegratorStep, reduced_lagged, "reduced-lagged")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_IntegratorStep, full, "full")->Unit(benchmark::kMicrosecond);

// --- whole runs ------------------------------------------------------------------------------

void whole_run(benchmark::State& state, const simcar::Scenario& s, const simcar::RunOptions& options = {}) {
  double simulated = 0;
  double peak_force = 0;
  integrate::RunStats st;
  for (auto _ : state) {
    const simcar::RunResult r = simcar::run_scenario(s, options);
    simulated += r.stats.simulated_time;
    peak_force = r.peak_axle1_left_force_lbf;
    st = r.stats;
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["dt_ms"] = 1e3 * s.dt_s;  // 0: the adaptive step
  state.counters["peak_lb"] = peak_force;
  state.counters["steps"] = static_cast<double>(st.steps);
  state.counters["evaluations"] = static_cast<double>(st.evaluations);
  state.counters["jacobians"] = static_cast<double>(st.jacobians);
}

// the default run: `simcar run` with no arguments (reduced-newton at its adaptive step and
// default tolerance), in-process
void BM_SampleRunDefault(benchmark::State& state) { whole_run(state, sample()); }
BENCHMARK(BM_SampleRunDefault)->Unit(benchmark::kMillisecond)->Iterations(3);
// the same run writing its timeseries.csv (2,340 rows of 89 numbers) and summary.json, as
// `simcar run` does, into a folder under the system's temporary directory
void BM_SampleRunWritten(benchmark::State& state) {
  simcar::RunOptions o;
  o.out_dir = (std::filesystem::temp_directory_path() / "simcar_bench_sample_run").string();
  whole_run(state, sample(), o);
  std::error_code ec;
  std::filesystem::remove_all(o.out_dir, ec);
}
BENCHMARK(BM_SampleRunWritten)->Unit(benchmark::kMillisecond)->Iterations(3);
// reduced-newton at the fixed 0.5 ms (dt_s = 0.0005; the default until the adaptive step became it)
void BM_SampleRunFixed(benchmark::State& state) {
  simcar::Scenario s = sample();
  s.dt_s = integrate::kDefaultFixedStep;
  whole_run(state, s);
}
BENCHMARK(BM_SampleRunFixed)->Unit(benchmark::kMillisecond)->Iterations(3);

// the adaptive run with the profile-based wheel/rail law (wheel_rail.law = profile, the shipped
// AAR-1B new wheel on 132RE rail; docs/contact.md), its one run building the contact table, beside
// BM_SampleRunDefault (the approximate law, the same settings); on the reduced model
// (reduced-newton's adaptive step, the default before `auto`), so that these two keep the
// meaning their earlier numbers in docs have.
simcar::Scenario sample_profile_law_adaptive() {
  simcar::Scenario s = sample();  // the default adaptive step
  s.wheel_rail_law.law = simcar::WheelRailLaw::profile;
  s.integrator = integrate::Integrator::reduced_newton;
  return s;
}
void BM_SampleRunAdaptiveProfileLaw(benchmark::State& state) { whole_run(state, sample_profile_law_adaptive()); }
BENCHMARK(BM_SampleRunAdaptiveProfileLaw)->Unit(benchmark::kMillisecond)->Iterations(1);
// the same run with its contact table already built: a study's or a limit search's later runs,
// which share the table (contact::shared_contact_table); one untimed run builds it first
void table_built_run(benchmark::State& state, const simcar::Scenario& s) {
  (void)simcar::run_scenario(s, {});
  whole_run(state, s);
}
void BM_SampleRunAdaptiveProfileLawTableBuilt(benchmark::State& state) {
  table_built_run(state, sample_profile_law_adaptive());
}
BENCHMARK(BM_SampleRunAdaptiveProfileLawTableBuilt)->Unit(benchmark::kMillisecond)->Iterations(1);
// the profile law at the scenario's default, integrator auto: the full model (full-implicit,
// simulate.hpp), table built; beside BM_SampleRunFullImplicit, the approximate law on the same
// integrator, for the cost of the law alone
void BM_SampleRunProfileLawAutoTableBuilt(benchmark::State& state) {
  simcar::Scenario s = sample();
  s.wheel_rail_law.law = simcar::WheelRailLaw::profile;
  table_built_run(state, s);
}
BENCHMARK(BM_SampleRunProfileLawAutoTableBuilt)->Unit(benchmark::kMillisecond)->Iterations(1);
void BM_SampleRunFullImplicit(benchmark::State& state) {
  simcar::Scenario s = sample();
  s.integrator = integrate::Integrator::full_implicit;
  whole_run(state, s);
}
BENCHMARK(BM_SampleRunFullImplicit)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_SampleRunMatched(benchmark::State& state, const char* integrator) {
  whole_run(state, at_matched(sample(), integrator));
}
BENCHMARK_CAPTURE(BM_SampleRunMatched, reduced_newton, "reduced-newton")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_SampleRunMatched, full, "full")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_SampleRunMatched, reduced_lagged, "reduced-lagged")->Unit(benchmark::kMillisecond)->Iterations(1);

// against speed: the sample run's track (1.5 in outward cusps on the high rail, 56.5/58.0 in,
// mu 0.5) in a 3 deg curve balanced at each speed (the 5 deg curve would need 12 in of
// superelevation at 60 mph), with the 15 mph matched settings
void BM_Speed(benchmark::State& state, const char* integrator) {
  simcar::Scenario s = sample(static_cast<double>(state.range(0)));
  s.track.curve_deg = 3.0;
  whole_run(state, at_matched(s, integrator));
}
// the speeds of the table in docs/performance.md, one whole run each
void speeds(benchmark::internal::Benchmark* b) {
  for (int mph : {5, 10, 15, 25, 40, 60}) b->Arg(mph);
  b->Unit(benchmark::kMillisecond)->Iterations(1);
}
BENCHMARK_CAPTURE(BM_Speed, default, "default")->Apply(speeds);
BENCHMARK_CAPTURE(BM_Speed, reduced_newton, "reduced-newton")->Apply(speeds);
BENCHMARK_CAPTURE(BM_Speed, full, "full")->Apply(speeds);

// a batch of report-like runs (outer-rail cusps, Table 5.2-2 style) on 1 and 2 threads
void BM_BatchThroughput(benchmark::State& state) {
  std::vector<simcar::BatchItem> items;
  for (double curve : {3.0, 5.0, 8.0, 10.0, 15.0})
    for (double gauge_max : {57.5, 58.0})
      for (double mu : {0.375, 0.5}) {
        simcar::Scenario s = at_matched(sample(), "reduced-newton");
        s.track.curve_deg = curve;
        s.track.gauge_max_in = gauge_max;
        s.wheel_rail.friction = mu;
        items.push_back({s, {}});
      }
  long runs = 0;
  for (auto _ : state) runs += static_cast<long>(simcar::run_batch(items, static_cast<int>(state.range(0))).size());
  state.counters["runs_per_s"] = benchmark::Counter(static_cast<double>(runs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BatchThroughput)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
