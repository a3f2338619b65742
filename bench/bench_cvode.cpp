// The peer in the benchmark (issue #10, item 4): SUNDIALS CVODE (BDF, Newton with a dense
// linear solver) on simcar's full 32-state model, side by side with simcar's own integrators,
// on the sample run (examples/scenarios/sample.json) and a speed sweep (5, 10, 15, 25 mph, the
// sample track in a 3 deg curve balanced at each speed, as docs/performance.md's "Against
// speed" table). Built only when SUNDIALS is found (bench/CMakeLists.txt).
//
// Every integrator starts from the same steady curving state (§5.2.1), runs the same course
// for the same time as `simcar run`, and is observed at the same points: every 1 ms of
// simulated time, where the model is evaluated and the peak lead outer wheel lateral force
// (channel axle1_left_lateral_force_lbf, its maximum) is taken. (simcar's own runs take their
// peaks at every step as well; here only the 1 ms points count, for every integrator alike.)
//
// CVODE: BDF, rtol 1e-3 (as issue #10 measured), absolute tolerances per state rtol times the
// floors simcar's error-controlled steps use (0.01 in, 0.1 in/s, 1e-4 rad, 1e-3 rad/s), either
// with CVODE's own dense finite-difference Jacobian (`cvode_fd`) or with the analytic
// model::jacobian (`cvode_analytic`), its step at most the largest simcar's error-controlled
// steps take (20 ms and a quarter of a joint's passing time). Its RHS evaluations count both the steps' and, for
// cvode_fd, the difference quotients' (CVodeGetNumLinRhsEvals).
//
// Counters: steps, evaluations (model evaluations, or RHS calls for CVODE; the 1 ms
// observations not counted), jacobians, peak_lb, sim_s_per_cpu_s (Google Benchmark's rate, CPU
// time of the benchmark thread) and sim_s_per_wall_s; on the sample run, for the integrators of
// the full model, also force_err_pct,
// the accuracy the comparison is made at: the largest error of the 16 extremes (maximum and
// minimum) of the eight wheels' lateral forces at the observation points, in % of each
// force's largest magnitude, against full-trbdf2 at tolerance 1e-7 (the converged run,
// computed once). CVODE is also run at rtol 3e-4 and 1e-4 on the sample run, to compare at
// the same accuracy (docs/performance.md).
#include <benchmark/benchmark.h>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "simcar/core/units.hpp"
#include "simcar/integrate/simulate.hpp"
#include "simcar/integrate/steady.hpp"
#include "simcar/model/vehicle.hpp"
#include "simcar/run/run.hpp"

namespace {

using namespace simcar;

constexpr double kObserve = 1e-3;  // s, the observation interval of every integrator
constexpr double kCvodeRtol = 1e-3;

Scenario sample(double mph = 0.0) {
  Scenario s = load_scenario(std::string(SIMCAR_SOURCE_DIR) + "/examples/scenarios/sample.json", {});
  if (mph > 0.0) {  // the speed sweep: the sample track in a 3 deg curve balanced at each speed
    s.speed_mph = mph;
    s.track.balance_speed_mph = mph;
    s.track.curve_deg = 3.0;
  }
  return s;
}

// the run's duration, as run_scenario takes it: the track and the run-out after it
double duration_of(const Scenario& s, const Prepared& p) { return run_end_in(s, p.geometry) / p.speed; }

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Outcome {
  // each wheel's lateral force at the observations, largest and smallest (left, right by axle);
  // max[0] is the peak lead outer force (axle 1 left)
  std::array<double, 8> max{-kInf, -kInf, -kInf, -kInf, -kInf, -kInf, -kInf, -kInf};
  std::array<double, 8> min{kInf, kInf, kInf, kInf, kInf, kInf, kInf, kInf};
  double peak() const { return max[0]; }
  void observe(const model::Data& d) {
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) {
        const double f = k == 0 ? d.wheelset[static_cast<std::size_t>(i)].force_left
                                : d.wheelset[static_cast<std::size_t>(i)].force_right;
        const auto w = static_cast<std::size_t>(2 * i + k);
        max[w] = std::max(max[w], f);
        min[w] = std::min(min[w], f);
      }
  }
  long steps = 0, evaluations = 0, jacobians = 0;
  double simulated = 0;
};

bool at_observation(double t) { return std::fabs(t / kObserve - std::round(t / kObserve)) < 1e-6; }

// simcar's own integrators through integrate::simulate
Outcome run_simcar(const Scenario& s, const Prepared& p, const model::State& x0, const integrate::Settings& set) {
  Outcome o;
  const integrate::RunStats st =
      integrate::simulate(p.model, p.course(), set, duration_of(s, p), x0, [&](const integrate::Sample& smp) {
        if (!at_observation(smp.time)) return;
        o.observe(smp.data);
      });
  o.steps = st.steps;
  o.evaluations = st.evaluations;
  o.jacobians = st.jacobians;
  o.simulated = st.simulated_time;
  return o;
}

// --- CVODE -----------------------------------------------------------------------------------

struct CvodeUser {
  const model::Model* m;
  integrate::Course course;
  model::Data d;
  model::StateMatrix J;
};

int rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
  auto& u = *static_cast<CvodeUser*>(user);
  const Eigen::Map<const model::State> x(N_VGetArrayPointer(y));
  model::State xdot;
  model::derivative(*u.m, x, integrate::input_vector(u.course.inputs(t)), u.d, xdot);
  std::copy(xdot.data(), xdot.data() + model::kStates, N_VGetArrayPointer(ydot));
  return xdot.allFinite() ? 0 : 1;  // > 0: recoverable, CVODE cuts the step
}

int jac(sunrealtype t, N_Vector y, N_Vector, SUNMatrix Jm, void* user, N_Vector, N_Vector, N_Vector) {
  auto& u = *static_cast<CvodeUser*>(user);
  const Eigen::Map<const model::State> x(N_VGetArrayPointer(y));
  model::jacobian(*u.m, x, integrate::input_vector(u.course.inputs(t)), u.d, u.J);
  for (int j = 0; j < model::kStates; ++j)
    for (int i = 0; i < model::kStates; ++i) SM_ELEMENT_D(Jm, i, j) = u.J(i, j);
  return 0;
}

void check(int flag, const char* what) {
  if (flag < 0) throw std::runtime_error(std::string("CVODE: ") + what + " failed (flag " + std::to_string(flag) + ")");
}

Outcome run_cvode(const Scenario& s, const Prepared& p, const model::State& x0, bool analytic,
                  double rtol = kCvodeRtol) {
  Outcome o;
  CvodeUser user{&p.model, p.course(), {}, {}};
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  N_Vector y = N_VNew_Serial(model::kStates, ctx), atol = N_VNew_Serial(model::kStates, ctx);
  std::copy(x0.data(), x0.data() + model::kStates, N_VGetArrayPointer(y));
  for (int k = 0; k < model::kDof; ++k) {  // the floors of simcar's error-controlled steps
    const bool length = k == model::body_lateral || k == model::body_vertical || k == model::body_vertical_bending ||
                        k == model::body_lateral_bending || k == model::truck_a_lateral || k == model::truck_b_lateral;
    NV_Ith_S(atol, 2 * k) = rtol * (length ? 0.01 : 1e-4);
    NV_Ith_S(atol, 2 * k + 1) = rtol * (length ? 0.1 : 1e-3);
  }
  void* mem = CVodeCreate(CV_BDF, ctx);
  SUNMatrix A = SUNDenseMatrix(model::kStates, model::kStates, ctx);
  SUNLinearSolver ls = SUNLinSol_Dense(y, A, ctx);
  check(CVodeInit(mem, rhs, 0.0, y), "CVodeInit");
  check(CVodeSetUserData(mem, &user), "CVodeSetUserData");
  check(CVodeSVtolerances(mem, rtol, atol), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(mem, ls, A), "CVodeSetLinearSolver");
  if (analytic) check(CVodeSetJacFn(mem, jac), "CVodeSetJacFn");
  check(CVodeSetMaxNumSteps(mem, 100000000L), "CVodeSetMaxNumSteps");
  // the largest step simcar's error-controlled steps take (integrate::Settings::max_step and a
  // quarter of a joint's passing time): without it CVODE, observing a steady state, grows its
  // step past the track's cusps and never sees them (7 steps for the 10 mph run)
  const auto& spec = p.geometry.spec();
  check(CVodeSetMaxStep(mem, std::min(integrate::Settings{}.max_step,
                                      integrate::kJointStepFraction *
                                          std::min(spec.lateral_joint_length, spec.vertical_joint_length) / p.speed)),
        "CVodeSetMaxStep");
  const double duration = duration_of(s, p);
  const long n = static_cast<long>(std::floor(duration / kObserve + 1e-9));
  model::Data d;
  const auto observe = [&](double t, N_Vector v) {
    const Eigen::Map<const model::State> x(N_VGetArrayPointer(v));
    model::evaluate(p.model, x, integrate::input_vector(user.course.inputs(t)), d);
    o.observe(d);
  };
  observe(0.0, y);
  double t = 0.0;
  for (long i = 1; i <= n; ++i) {
    check(CVode(mem, i * kObserve, y, &t, CV_NORMAL), "CVode");
    observe(t, y);
  }
  long v = 0;
  CVodeGetNumSteps(mem, &v);
  o.steps = v;
  CVodeGetNumRhsEvals(mem, &v);
  o.evaluations = v;
  CVodeGetNumLinRhsEvals(mem, &v);
  o.evaluations += v;
  CVodeGetNumJacEvals(mem, &v);
  o.jacobians = v;
  o.simulated = t;
  CVodeFree(&mem);
  SUNLinSolFree(ls);
  SUNMatDestroy(A);
  N_VDestroy(atol);
  N_VDestroy(y);
  SUNContext_Free(&ctx);
  return o;
}

// --- the benchmarks --------------------------------------------------------------------------

enum class Method {
  reduced_default,
  reduced_fixed,
  full_dopri,
  full_implicit,
  full_trbdf2,
  cvode_fd,
  cvode_analytic,
  cvode_analytic_rtol_3e_4,
  cvode_analytic_rtol_1e_4
};

Outcome run(Method method, const Scenario& s, const Prepared& p, const model::State& x0) {
  integrate::Settings set;
  set.tolerance = s.tolerance;
  set.output_interval = kObserve;
  switch (method) {
    case Method::reduced_default:  // the scenarios' default: the adaptive step (dt_s = 0) at its tolerance
      set.method = integrate::Integrator::reduced_newton;
      set.dt = Scenario{}.dt_s;
      break;
    case Method::reduced_fixed:  // the fixed step of 0.5 ms (the default until the adaptive step became it)
      set.method = integrate::Integrator::reduced_newton;
      set.dt = integrate::kDefaultFixedStep;
      break;
    case Method::full_dopri:  // observed every 1 ms by its dense output
      set.method = integrate::Integrator::full;
      set.dt = kObserve;
      set.relative_tolerance = s.full_relative_tolerance;
      set.absolute_tolerance = s.full_absolute_tolerance;
      break;
    case Method::full_implicit: set.method = integrate::Integrator::full_implicit; break;
    case Method::full_trbdf2: set.method = integrate::Integrator::full_trbdf2; break;
    case Method::cvode_fd: return run_cvode(s, p, x0, false);
    case Method::cvode_analytic: return run_cvode(s, p, x0, true);
    case Method::cvode_analytic_rtol_3e_4: return run_cvode(s, p, x0, true, 3e-4);
    case Method::cvode_analytic_rtol_1e_4: return run_cvode(s, p, x0, true, 1e-4);
  }
  return run_simcar(s, p, x0, set);
}

// the converged run the sample's accuracy is measured against: full-trbdf2 (TR-BDF2, a method
// independent of full-implicit's NDF and of CVODE's BDF) at tolerance 1e-7
const Outcome& converged_sample(const Scenario& s, const Prepared& p, const model::State& x0) {
  static const Outcome o = [&] {
    integrate::Settings set;
    set.method = integrate::Integrator::full_trbdf2;
    set.tolerance = 1e-7;
    set.output_interval = kObserve;
    return run_simcar(s, p, x0, set);
  }();
  return o;
}

// the largest error of the wheels' lateral-force extremes against `ref`, % of each force's magnitude
double force_error_pct(const Outcome& o, const Outcome& ref) {
  double worst = 0;
  for (std::size_t w = 0; w < ref.max.size(); ++w) {
    const double mag = std::max(std::fabs(ref.max[w]), std::fabs(ref.min[w]));
    if (mag > 0) worst = std::max({worst, std::fabs(o.max[w] - ref.max[w]) / mag, std::fabs(o.min[w] - ref.min[w]) / mag});
  }
  return 100 * worst;
}

void whole_run(benchmark::State& state, Method method, const Scenario& s, bool accuracy = false) {
  const Prepared p(s);
  const model::State x0 = integrate::solve_steady(p.model, p.start_inputs()).x;
  Outcome o;
  double simulated = 0, wall = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    o = run(method, s, p, x0);
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    simulated += o.simulated;
  }
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["sim_s_per_wall_s"] = simulated / wall;
  state.counters["peak_lb"] = o.peak();
  state.counters["steps"] = static_cast<double>(o.steps);
  state.counters["evaluations"] = static_cast<double>(o.evaluations);
  state.counters["jacobians"] = static_cast<double>(o.jacobians);
  state.counters["cpu_s_per_sim_s"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  if (accuracy) state.counters["force_err_pct"] = force_error_pct(o, converged_sample(s, p, x0));
}

// the full model's integrators (the reduced model converges to another answer: docs/vehicle.md)
bool full_model(Method m) { return m != Method::reduced_default && m != Method::reduced_fixed; }

void BM_Sample(benchmark::State& state, Method method) { whole_run(state, method, sample(), full_model(method)); }
void BM_Speed(benchmark::State& state, Method method) {
  whole_run(state, method, sample(static_cast<double>(state.range(0))));
}

#define SIMCAR_PEER(name)                                                                         \
  BENCHMARK_CAPTURE(BM_Sample, name, Method::name)->Unit(benchmark::kMillisecond)->Iterations(3); \
  BENCHMARK_CAPTURE(BM_Speed, name, Method::name)                                                 \
      ->Arg(5)                                                                                    \
      ->Arg(10)                                                                                   \
      ->Arg(15)                                                                                   \
      ->Arg(25)                                                                                   \
      ->Unit(benchmark::kMillisecond)                                                             \
      ->Iterations(1)

SIMCAR_PEER(reduced_default);
SIMCAR_PEER(reduced_fixed);
SIMCAR_PEER(full_dopri);
SIMCAR_PEER(full_implicit);
SIMCAR_PEER(full_trbdf2);
SIMCAR_PEER(cvode_fd);
SIMCAR_PEER(cvode_analytic);
// CVODE at tighter tolerances: the comparison at the same accuracy (force_err_pct)
BENCHMARK_CAPTURE(BM_Sample, cvode_analytic_rtol_3e_4, Method::cvode_analytic_rtol_3e_4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Sample, cvode_analytic_rtol_1e_4, Method::cvode_analytic_rtol_1e_4)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
