// The three integrators: see simcar/integrate/simulate.hpp.
#include "simcar/integrate/simulate.hpp"

#include <Eigen/Dense>
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "simcar/core/error.hpp"
#include "simcar/model/linear.hpp"
#include "simcar/core/units.hpp"

namespace simcar::integrate {

using model::Coords;
using model::InputVector;
using model::kBodyDof;
using model::kDof;
using model::kStates;
using model::State;

std::string to_string(Integrator i) { return name_of(i); }

Integrator integrator_from_string(const std::string& name) { return parse_choice<Integrator>("integrator", name); }

namespace {

// fails the run, naming where
[[noreturn]] void fail(const Course& c, double t, const std::string& what) {
  throw NumericalError("at t = " + detail::format_number(t) + " s, distance " +
                       detail::format_number(units::in_to_ft(c.distance(t))) + " ft: " + what);
}

void require_finite(const Course& c, double t, const State& x) {
  if (x.allFinite()) return;
  int k = 0;
  for (; k < kStates; ++k)
    if (!std::isfinite(x[k])) break;
  fail(c, t, "state " + std::to_string(k + 1) + " is not finite (the run diverged)");
}

// App. B: the model is of small motions about the balanced equilibrium; a state far outside
// them means the integration has diverged (or the car has left the track)
void require_physical(const Course& c, double t, const State& x) {
  static const char* names[kDof] = {"body lateral",
                                    "body vertical",
                                    "body roll",
                                    "body pitch",
                                    "body yaw",
                                    "body twist",
                                    "body vertical bending",
                                    "body lateral bending",
                                    "truck A lateral",
                                    "truck A yaw",
                                    "truck A sideframe yaw",
                                    "truck B lateral",
                                    "truck B yaw",
                                    "truck B sideframe yaw",
                                    "bolster A roll",
                                    "bolster B roll"};
  for (int k = 0; k < kDof; ++k) {
    const bool length = k == model::body_lateral || k == model::body_vertical || k == model::truck_a_lateral ||
                        k == model::truck_b_lateral;
    const double bound = length ? 12.0 : 0.5;  // in, or rad (about 29 deg)
    if (std::fabs(x[2 * k]) > bound)
      fail(c, t,
           std::string(names[k]) + " = " + detail::format_number(x[2 * k]) + (length ? " in" : " rad") +
               " is outside the model's range (|value| <= " + detail::format_number(bound) + "): the run diverged");
  }
}

// thrown by the emitter to end a run at a derailment; caught in simulate()
struct Derailed {
  Derailment what;
};

void check_derailment(const Course& c, double t, const model::Data& d) {
  for (int i = 0; i < 4; ++i) {
    const auto& w = d.wheelset[i];
    const double lap = std::max(w.overlap_left, w.overlap_right);
    if (lap > kDerailedOverlapIn)
      throw Derailed{{true, t, c.distance(t), i + 1, w.overlap_left >= w.overlap_right, lap}};
  }
}

// App. B.3.1, §3.3: the wheel/rail law is written for small yaw of a wheelset relative to the
// track (tan psi ~ psi, creepages linear in psi). A wheelset yawing past kSmallMotionYawRad
// relative to the track before any flange has climbed kDerailedOverlapIn has left the model's
// range: that is a numerical failure of the run (a blow-up), never a derailment.
void require_small_motion(const Course& c, double t, const model::Data& d) {
  for (int i = 0; i < 4; ++i) {
    const double psi = d.local[model::axle_yaw_connection(i)];
    if (std::fabs(psi) > kSmallMotionYawRad)
      fail(c, t,
           "axle " + std::to_string(i + 1) + " yaw relative to the track = " +
               detail::format_number(units::rad_to_deg(psi)) + " deg is outside the model's small-motion range (|yaw| <= " +
               detail::format_number(units::rad_to_deg(kSmallMotionYawRad)) +
               " deg) before any flange climbed the rail: the run diverged");
  }
}

// calls the observer with a freshly evaluated workspace
struct Emitter {
  const model::Model& m;
  const Course& course;
  const Observer& observe;
  model::Data d;
  void operator()(double t, const State& x) {
    const track::Inputs in = course.inputs(t);
    check(t, x);
    model::evaluate(m, x, input_vector(in), d);
    require_small_motion(course, t, d);
    observe(Sample{t, course.distance(t), x, d, in});
    check_derailment(course, t, d);
  }
  // for an integrator that has just evaluated the model at (t, x) itself
  void operator()(double t, const State& x, const track::Inputs& in, const model::Data& evaluated) {
    check(t, x);
    require_small_motion(course, t, evaluated);
    observe(Sample{t, course.distance(t), x, evaluated, in});
    check_derailment(course, t, evaluated);
  }
  void check(double t, const State& x) const {
    require_finite(course, t, x);
    require_physical(course, t, x);
  }
};

RunStats run_full(const model::Model& m, const Course& course, const Settings& s, double duration, State x,
                  Emitter& emit, RunStats& st) {
  namespace odeint = boost::numeric::odeint;
  using Stepper = odeint::runge_kutta_dopri5<State, double, State, double, odeint::vector_space_algebra>;
  model::Data d;
  auto system = [&](const State& xs, State& dxdt, double t) {
    model::derivative(m, xs, input_vector(course.inputs(t)), d, dxdt);
    ++st.evaluations;
  };
  auto observer = [&](const State& xs, double t) { emit(t, xs); };
  st.steps = static_cast<long>(
      odeint::integrate_const(odeint::make_dense_output(s.absolute_tolerance, s.relative_tolerance, Stepper()), system,
                              x, 0.0, duration, s.dt, observer));
  st.simulated_time = duration;
  return st;
}

// the reduced model's x_1 rates: body q', body q'', truck q' (= x_2)
State reduced_rates(const model::Model& m, const State& x, const InputVector& u, model::Data& d) {
  State r;
  model::derivative(m, x, u, d, r);
  for (int k = kBodyDof; k < kDof; ++k) r[2 * k + 1] = 0.0;  // truck velocities are algebraic
  return r;
}

RunStats run_reduced_lagged(const model::Model& m, const Course& course, const Settings& s, double duration, State x,
                            Emitter& emit, RunStats& st) {
  model::Data d;
  // F22: the truck equations' dependence on the truck velocities in the linear model
  const model::Linearization lin = model::linearize(m);
  Eigen::Matrix<double, model::kTruckDof, model::kTruckDof> f22;
  for (int i = 0; i < model::kTruckDof; ++i)
    for (int j = 0; j < model::kTruckDof; ++j)
      f22(i, j) = lin.F(2 * (kBodyDof + i) + 1, 2 * (kBodyDof + j) + 1) * m.mass[kBodyDof + i];
  const Eigen::PartialPivLU<decltype(f22)> f22_lu(f22);
  const long n = std::lround(duration / s.dt);
  InputVector u0 = input_vector(course.inputs(0.0));
  emit(0.0, x);
  for (long i = 0; i < n; ++i) {
    const double t1 = (i + 1) * s.dt;
    const InputVector u1 = input_vector(course.inputs(t1));
    const State rate0 = reduced_rates(m, x, u0, d);  // x_1'(n)
    // x_2,n+1 = x_2,n - F22^-1 Q_T(x_1,n, x_2,n, u_n+1)
    model::evaluate(m, x, u1, d);
    const Eigen::Matrix<double, model::kTruckDof, 1> q_t = d.generalized_force.tail<model::kTruckDof>();
    const Eigen::Matrix<double, model::kTruckDof, 1> dx2 = f22_lu.solve(q_t);
    State x_mid = x;
    for (int k = 0; k < model::kTruckDof; ++k) x_mid[2 * (kBodyDof + k) + 1] -= dx2[k];
    const State rate1 = reduced_rates(m, x_mid, u1, d);  // x_1'(n+1) from x_1,n, x_2,n+1, u_n+1
    st.evaluations += 3;
    State xn = x + 0.5 * s.dt * (rate0 + rate1);
    for (int k = kBodyDof; k < kDof; ++k) xn[2 * k + 1] = x_mid[2 * k + 1];
    x = xn;
    u0 = u1;
    ++st.steps;
    emit(t1, x);
  }
  st.simulated_time = n * s.dt;
  return st;
}

// The coupled step of reduced-newton: the trapezoidal rule on the body, backward Euler on the
// truck displacements, the algebraic truck equations at the end of the step (see theta_).
class NewtonStepper {
 public:
  NewtonStepper(const model::Model& m, double dt) : m_(m), h_(dt) {
    const model::Linearization lin = model::linearize(m);
    for (int k = 0; k < kDof; ++k) {
      // truck residuals in velocity units: Q_k over the linear damping of its own velocity
      const double c = std::fabs(lin.F(2 * k + 1, 2 * k + 1)) * m.mass[k];
      scale_[k] = c > 0.0 ? 1.0 / c : h_ / m.mass[k];
      weight_[2 * k] = 1e-9;      // in or rad
      weight_[2 * k + 1] = 1e-6;  // in/s or rad/s
    }
  }

  // advances x (at t, with the rates of start() or the last step) to t + h with inputs u1;
  // leaves data() evaluated at the new state
  void step(const Course& course, double t, State& x, const InputVector& u1, RunStats& st) {
    const State x0 = x;
    const State rate0 = rate_;
    for (int attempt = 0; attempt < 3; ++attempt) {
      const bool inertia = attempt == 2;
      if (attempt > 0 || !have_jacobian_ || inertia != jacobian_inertia_) form_jacobian(x0, rate0, x, u1, inertia, st);
      State z = x0 + h_ * rate0;  // explicit Euler predictor (truck velocities: the last ones)
      bool ok = false;
      double previous = std::numeric_limits<double>::infinity();
      // attempt 0: modified Newton (the last Jacobian); then full Newton, which a piecewise-
      // linear system needs where an element changes segment during the iteration
      for (int it = 0; it < 20; ++it) {
        if (attempt > 0 && it > 0) form_jacobian(x0, rate0, z, u1, inertia, st);
        const State r = residual(x0, rate0, z, u1, inertia);
        ++st.evaluations;
        State dz = lu_.solve(-r);
        if (!dz.allFinite()) break;
        if (attempt > 0) {  // damped: backtrack until the residual falls (segments can make Newton cycle)
          const double r0 = r.norm();
          for (int b = 0; b < 12 && residual(x0, rate0, z + dz, u1, inertia).norm() > r0; ++b) dz *= 0.5;
          st.evaluations += 1;
        }
        z += dz;
        const double size = dz.cwiseAbs().cwiseQuotient(weight_ + 1e-10 * z.cwiseAbs()).maxCoeff();
        if (size <= 1.0) {
          ok = true;
          break;
        }
        if (attempt == 0 && it > 2 && size > 0.5 * previous) break;  // slow: refresh the Jacobian
        previous = size;
      }
      if (ok) {
        x = z;
        rate_ = reduced_rates(m_, x, u1, d_);
        ++st.evaluations;
        if (inertia) ++st.fallback_steps;
        return;
      }
    }
    fail(course, t + h_, "reduced-newton: the step's Newton iteration did not converge");
  }

  void start(const State& x0, const InputVector& u0) { rate_ = reduced_rates(m_, x0, u0, d_); }
  const model::Data& data() const { return d_; }

 private:
  State residual(const State& x0, const State& rate0, const State& z, const InputVector& u1, bool inertia) {
    State rate1;
    model::derivative(m_, z, u1, d_, rate1);
    State r;
    for (int k = 0; k < kDof; ++k) {
      // positions: the trapezoidal rule for the body, the theta rule for the trucks (theta_)
      const double theta = k < kBodyDof ? 0.5 : theta_;
      r[2 * k] = z[2 * k] - x0[2 * k] - h_ * ((1.0 - theta) * x0[2 * k + 1] + theta * z[2 * k + 1]);
      if (k < kBodyDof) {
        r[2 * k + 1] = z[2 * k + 1] - x0[2 * k + 1] - 0.5 * h_ * (rate0[2 * k + 1] + rate1[2 * k + 1]);
      } else {
        double q = d_.generalized_force[k];
        if (inertia) q -= m_.mass[k] * (z[2 * k + 1] - x0[2 * k + 1]) / h_;
        r[2 * k + 1] = scale_[k] * q;
      }
    }
    return r;
  }

  void form_jacobian(const State& x0, const State& rate0, const State& z, const InputVector& u1, bool inertia,
                     RunStats& st) {
    const State r = residual(x0, rate0, z, u1, inertia);
    Eigen::Matrix<double, kStates, kStates> J;
    for (int j = 0; j < kStates; ++j) {
      State zp = z;
      const double hj = 1e-7 * std::max(j % 2 == 0 ? 1e-2 : 1.0, std::fabs(z[j]));
      zp[j] += hj;
      J.col(j) = (residual(x0, rate0, zp, u1, inertia) - r) / hj;
    }
    st.evaluations += kStates + 1;
    ++st.jacobians;
    lu_.compute(J);
    have_jacobian_ = lu_.rcond() > 1e-15;
    jacobian_inertia_ = inertia;
  }

  const model::Model& m_;
  double h_;
  model::Data d_;
  State rate_ = State::Zero();  // x_1' at the current state
  // The truck displacements' rule, q_n+1 = q_n + h ((1 - theta) v_n + theta v_n+1), theta = 1:
  // backward Euler, L-stable and stiffly accurate. The truck velocities are algebraic (fixed by
  // Q_T = 0 at the end of the step), so with theta = 1 each is the difference quotient of its
  // displacement over the step and nothing carries over from the step before. With the
  // trapezoidal rule (theta = 1/2), where saturated creep and flange forces leave a truck
  // equation depending on the position alone, the velocity the position constraint dictates
  // alternated in sign from step to step and grew; theta = 0.55 damped it only partly, and the
  // derailment verdicts of the edge runs (5/10, 5/11, T/32, x/6) changed with the step. BDF2 on
  // the truck displacements (tried) blew up in the same runs. The price is first order in the
  // truck displacements: the sample run's peak lead outer force is 19,102 lb at 1 ms, 19,117 at
  // 0.25 ms and 19,120 at 0.1 ms (0.1 % at the default step). The body keeps the trapezoidal
  // rule (second order, no numerical damping of its soft modes).
  static constexpr double theta_ = 1.0;
  Coords scale_;
  State weight_;
  Eigen::PartialPivLU<Eigen::Matrix<double, kStates, kStates>> lu_;
  bool have_jacobian_ = false;
  bool jacobian_inertia_ = false;
};

RunStats run_reduced_newton(const model::Model& m, const Course& course, const Settings& s, double duration, State x,
                            Emitter& emit, RunStats& st) {
  NewtonStepper stepper(m, s.dt);
  track::Inputs in = course.inputs(0.0);
  stepper.start(x, input_vector(in));
  const long n = std::lround(duration / s.dt);
  emit(0.0, x, in, stepper.data());
  for (long i = 0; i < n; ++i) {
    const double t1 = (i + 1) * s.dt;
    in = course.inputs(t1);
    stepper.step(course, i * s.dt, x, input_vector(in), st);
    ++st.steps;
    emit(t1, x, in, stepper.data());
  }
  st.simulated_time = n * s.dt;
  return st;
}

}  // namespace

RunStats simulate(const model::Model& m, const Course& course, const Settings& s, double duration, const State& x0,
                  const Observer& observe) {
  require_in_range("dt_s", s.dt, 1e-7, 1.0, "s");
  require_in_range("duration_s", duration, 0.0, 1e6, "s");
  if (course.track == nullptr) throw InputError("track", "the course has no track");
  Emitter emit{m, course, observe, {}};
  RunStats st;  // kept when a derailment ends the run early: its steps and evaluations so far
  try {
    switch (s.method) {
      case Integrator::full: return run_full(m, course, s, duration, x0, emit, st);
      case Integrator::reduced_lagged: return run_reduced_lagged(m, course, s, duration, x0, emit, st);
      case Integrator::reduced_newton: return run_reduced_newton(m, course, s, duration, x0, emit, st);
    }
  } catch (const Derailed& stop) {
    st.derailment = stop.what;
    st.simulated_time = stop.what.time;
    return st;
  }
  return {};
}

}  // namespace simcar::integrate
