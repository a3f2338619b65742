// integrate/ndf.hpp: the variable-order NDF (full-implicit's method) on a system with a known
// solution: 16 independent damped oscillators (q' = v, v' = -w^2 q - 2 zeta w v), states
// interleaved as the vehicle's, slow lightly damped modes beside stiff critically damped ones.
#include <catch2/catch.hpp>

#include <cmath>

#include "simcar/integrate/ndf.hpp"

using simcar::integrate::Ndf;
using simcar::model::kDof;
using simcar::model::kStates;
using State = simcar::model::State;
using Matrix = simcar::integrate::SchurNewtonMatrix::Matrix;

namespace {

struct Oscillators {
  std::array<double, kDof> w{}, zeta{};
  long evaluations = 0, jacobians = 0;
  explicit Oscillators(bool stiff) {
    for (int k = 0; k < kDof; ++k) {
      const bool fast = stiff && k % 4 == 3;  // a quarter: critically damped at 1e4 1/s
      w[static_cast<std::size_t>(k)] = fast ? 1e4 : 2.0 * M_PI * (0.5 + 0.25 * k);
      zeta[static_cast<std::size_t>(k)] = fast ? 1.0 : 0.02 + 0.01 * k;
    }
  }
  void rates(double, const State& z, State& f) {
    ++evaluations;
    for (int k = 0; k < kDof; ++k) {
      const double wk = w[static_cast<std::size_t>(k)], zk = zeta[static_cast<std::size_t>(k)];
      f[2 * k] = z[2 * k + 1];
      f[2 * k + 1] = -wk * wk * z[2 * k] - 2.0 * zk * wk * z[2 * k + 1];
    }
  }
  void jacobian(double, const State&, Matrix& J) {
    ++jacobians;
    J.setZero();
    for (int k = 0; k < kDof; ++k) {
      const double wk = w[static_cast<std::size_t>(k)], zk = zeta[static_cast<std::size_t>(k)];
      J(2 * k, 2 * k + 1) = 1.0;
      J(2 * k + 1, 2 * k) = -wk * wk;
      J(2 * k + 1, 2 * k + 1) = -2.0 * zk * wk;
    }
  }
  // the exact solution from x0 at time t
  State exact(const State& x0, double t) const {
    State x;
    for (int k = 0; k < kDof; ++k) {
      const double wk = w[static_cast<std::size_t>(k)], zk = zeta[static_cast<std::size_t>(k)];
      const double q0 = x0[2 * k], v0 = x0[2 * k + 1], s = zk * wk;
      if (zk >= 1.0) {  // critically damped: q = (q0 + (v0 + w q0) t) e^-wt
        const double b = v0 + wk * q0, e = std::exp(-wk * t);
        x[2 * k] = (q0 + b * t) * e;
        x[2 * k + 1] = (b - wk * (q0 + b * t)) * e;
      } else {
        const double wd = wk * std::sqrt(1.0 - zk * zk), a = q0, b = (v0 + s * q0) / wd, e = std::exp(-s * t);
        const double c = std::cos(wd * t), sn = std::sin(wd * t);
        x[2 * k] = e * (a * c + b * sn);
        x[2 * k + 1] = e * ((-s * a + wd * b) * c + (-s * b - wd * a) * sn);
      }
    }
    return x;
  }
};

State start_state() {
  State x0;
  for (int k = 0; k < kDof; ++k) {
    x0[2 * k] = 0.1 * (k + 1);
    x0[2 * k + 1] = 0.0;
  }
  return x0;
}

constexpr double kFloor = 1e-2;

struct Run {
  double error = 0;  // the largest error at the steps, over kFloor + the state's running peak
  long steps = 0, high_order_steps = 0;
  std::array<long, Ndf<Oscillators>::kMaxOrder + 1> by_order{};
};

Run integrate(Oscillators& sys, double tolerance, double until, int max_order = Ndf<Oscillators>::kMaxOrder) {
  const State x0 = start_state();
  Ndf<Oscillators> ndf(sys, State::Constant(kFloor), tolerance, 0.2, max_order);
  ndf.start(0.0, x0, 1e-3);
  Run r;
  State peak = x0.cwiseAbs();  // the running peak of the exact solution
  double t = 0.0;
  while (t < until * (1.0 - 1e-14)) {
    ndf.set_step(std::min(ndf.next_step(), until - t));
    while (!ndf.attempt(t)) REQUIRE(ndf.next_step() > 1e-10);
    t += ndf.last_step();
    ++r.steps;
    const State exact = sys.exact(x0, t);
    peak = peak.cwiseMax(exact.cwiseAbs());
    const State e = (ndf.state() - exact).cwiseAbs();
    r.error = std::max(r.error, e.cwiseQuotient((peak.array() + kFloor).matrix()).maxCoeff());
  }
  r.by_order = ndf.counts().accepted_by_order;
  r.high_order_steps = ndf.counts().accepted_by_order[3] + ndf.counts().accepted_by_order[4] +
                       ndf.counts().accepted_by_order[5];
  return r;
}

}  // namespace

TEST_CASE("ndf: on damped oscillators the error falls with the tolerance and stays near it", "[integrate][ndf]") {
  double previous = 1.0;
  for (double tol : {1e-3, 1e-4, 1e-5, 1e-6}) {
    Oscillators sys(false);
    const Run r = integrate(sys, tol, 3.0);
    INFO("tolerance " << tol << ": error " << r.error << ", " << r.steps << " steps");
    CHECK(r.error < previous);
    // a local error per step of the tolerance, over about 3 s of some 6 oscillations of the
    // slowest mode: the global error within a small multiple of it
    CHECK(r.error < 30.0 * tol);
    previous = r.error;
  }
}

TEST_CASE("ndf: a smooth problem at a tight tolerance is taken at the higher orders", "[integrate][ndf]") {
  Oscillators sys(false);
  const Run r = integrate(sys, 1e-6, 3.0);
  INFO(r.high_order_steps << " of " << r.steps << " steps at orders 3-5");
  CHECK(r.high_order_steps * 10 > r.steps * 8);
}

TEST_CASE("ndf: the order stays within max_order, and a lower order needs more steps", "[integrate][ndf]") {
  Oscillators a(false), b(false);
  const Run top = integrate(a, 1e-6, 3.0), two = integrate(b, 1e-6, 3.0, 2);
  INFO("orders up to 5: " << top.steps << " steps; up to 2: " << two.steps);
  CHECK(two.by_order[3] + two.by_order[4] + two.by_order[5] == 0);
  CHECK(two.by_order[2] > 0);
  CHECK(two.steps > 2 * top.steps);
  // each step's local error is at most the tolerance (of the running peaks), and the damped
  // oscillators do not amplify an error: the global error is at most their sum
  CHECK(two.error < static_cast<double>(two.steps) * 1e-6);
}

TEST_CASE("ndf: stiff modes do not limit the step", "[integrate][ndf]") {
  Oscillators smooth(false), stiff(true);
  const Run a = integrate(smooth, 1e-4, 3.0), b = integrate(stiff, 1e-4, 3.0);
  INFO("without the stiff modes " << a.steps << " steps, with them " << b.steps << "; errors " << a.error << ", "
                                  << b.error);
  CHECK(b.error < 30.0 * 1e-4);
  // an explicit method would need about 3 s x 1e4 1/s / 2 = 15,000 steps; the NDF's A(alpha)
  // stability takes the stiff modes' real eigenvalues (-1e4) at any step: only the start,
  // where they decay, costs steps
  CHECK(b.steps < a.steps + 200);
  CHECK(stiff.jacobians == 1);  // linear: the first Jacobian is exact and serves the whole run
}

TEST_CASE("ndf: the interpolant ends at the step's end and follows the solution inside it", "[integrate][ndf]") {
  Oscillators sys(false);
  const State x0 = start_state();
  Ndf<Oscillators> ndf(sys, State::Constant(kFloor), 1e-5, 0.2);
  ndf.start(0.0, x0, 1e-3);
  double t = 0.0, worst = 0.0;
  State peak = x0.cwiseAbs(), previous = x0;
  for (int i = 0; i < 200; ++i) {
    while (!ndf.attempt(t)) REQUIRE(ndf.next_step() > 1e-10);
    const double h = ndf.last_step();
    CHECK((ndf.interpolate(1.0) - ndf.state()).cwiseAbs().maxCoeff() <= 1e-12);
    // and starts at the step's start: the polynomial through the last k + 1 points
    CHECK((ndf.interpolate(0.0) - previous).cwiseAbs().maxCoeff() <= 1e-9 * (x0.cwiseAbs().maxCoeff() + kFloor));
    previous = ndf.state();
    for (double theta : {0.25, 0.5, 0.75}) {
      const State exact = sys.exact(x0, t + theta * h);
      peak = peak.cwiseMax(exact.cwiseAbs());
      const State e = (ndf.interpolate(theta) - exact).cwiseAbs();
      worst = std::max(worst, e.cwiseQuotient((peak.array() + kFloor).matrix()).maxCoeff());
    }
    t += h;
  }
  INFO("worst interpolation error " << worst << " of each state's running peak");
  CHECK(worst < 30.0 * 1e-5);
}
