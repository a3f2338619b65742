#pragma once
/// \file ndf.hpp
/// The full model's implicit integrator (`full-implicit`, which takes orders up to 4:
/// simulate.cpp): the numerical differentiation formulas (NDF) of orders 1 to 5, variable
/// order and quasi-constant step, in the
/// backward-difference form of Shampine & Reichelt, "The MATLAB ODE suite" (SIAM J. Sci.
/// Comput. 18, 1997, 1-22: MATLAB's ode15s; the same form as SciPy's `BDF`).
///
/// The state's history is kept as backward differences D_0 = y_n, D_1, ..., D_(k+2) of the
/// interpolating polynomial on a grid of equal steps h. A step of order k solves
///     (1 - kappa_k) gamma_k (y - y_pred) + sum_(j=1..k) gamma_j D_j = h f(y)
/// with y_pred = sum_(j=0..k) D_j, gamma_j = sum_(i=1..j) 1/i and Klopfenstein's kappa_k
/// (-0.185, -1/9, -0.0823, -0.0415, 0: order 5 is BDF5): at orders 1 and 2 smaller error
/// constants than the BDFs' at the same A-stability; at 3 and 4 smaller ones for a little less
/// stability (A(alpha) 80 and 66 degrees against the BDFs' 86 and 73; order 5, 51). Its local error
/// is (kappa_k gamma_k + 1/(k+1)) (y - y_pred). A change of step rescales the differences
/// (D <- (R U)^T D, Shampine & Reichelt sec. 2); the step changes only after a rejection or
/// after k + 1 equal steps, when the order k-1, k or k+1 that allows the longest next step is
/// taken (their errors from D_k, y - y_pred and D_(k+2)).
///
/// Newton: the matrix I - (h / alpha_k) J with J = dx'/dx, solved by its Schur complement on
/// the velocities (newton_matrix.hpp), J kept across steps and formed again (at the
/// predictor) only when the iteration does not converge with it, the factorisation kept while
/// h / alpha_k changes by less than kReuseBand. The iteration's error after
/// an update is estimated as eta times the update (Hairer & Wanner 1996, IV.8, eq. 8.10), eta
/// from its contraction, or before a second update from the last solve's (raised to the power
/// 0.8 at each use, so that a rate not measured for a while grows towards 1 and forces a
/// second update that measures it: RADAU5's rule, Hairer & Wanner IV.8, with no bound on the
/// first update's size; TR-BDF2's stages, simulate.cpp, also ask that it be within the
/// weights, which here took 1.13 times the evaluations on the sample run for the same error,
/// 0.30 against 0.31 %); it stops when that is below `newton_tolerance` of the
/// weights, abandons when it contracts by less than a factor 1 or would not get there in
/// kNewtonMax updates. A solve that does not converge with a fresh Jacobian halves the step.
///
/// Error: max over the states of |error_i| / w_i, w_i = tolerance (floor_i + the running peak
/// of |x_i|, or |x_i| of the predictor where larger), the weights and norm of the reduced
/// model's TR-BDF2 (simulate.cpp); the order choice after a step uses the running peaks.
///
/// `System` provides, for a state z at time t (the integrator evaluates only at the step's end
/// time t + h, so a system caches its inputs by time):
///   void rates(double t, const model::State& z, model::State& f);     // f = x'(z)
///   void jacobian(double t, const model::State& z, model::StateMatrix& J);  // dx'/dz
/// and its states are interleaved (q_0, v_0, q_1, v_1, ...) with q_k' = v_k (newton_matrix.hpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "simcar/integrate/newton_matrix.hpp"
#include "simcar/model/state.hpp"

namespace simcar::integrate {

template <class System>
class Ndf {
 public:
  using State = model::State;
  using Matrix = SchurNewtonMatrix::Matrix;
  static constexpr int kMaxOrder = 5;
  static constexpr int kNewtonMax = 4;  ///< updates a step's Newton iteration may take

  /// Counts since construction.
  struct Counts {
    long factorizations = 0, rejected = 0;
    std::array<long, kMaxOrder + 1> accepted_by_order{};  ///< [k]: steps accepted at order k
  };

  /// `floor`: each state's scale floor (its weight is tolerance (floor + running peak));
  /// `newton_tolerance`: the Newton iteration's error allowed, a fraction of the weights;
  /// `max_order`: the highest order taken, 1 to kMaxOrder (orders 1 and 2 are A-stable; 3, 4
  /// and 5 are A(alpha)-stable with alpha 80, 66 and 51 degrees).
  Ndf(System& system, const State& floor, double tolerance, double newton_tolerance, int max_order = kMaxOrder)
      : sys_(system),
        floor_(floor),
        tolerance_(tolerance),
        newton_tol_(newton_tolerance),
        max_order_(std::clamp(max_order, 1, kMaxOrder)) {
    // Shampine & Reichelt 1997, sec. 2 and its table of kappa: gamma_k, alpha_k = (1 - kappa_k)
    // gamma_k and the error constants kappa_k gamma_k + 1 / (k + 1)
    constexpr double kappa[kMaxOrder + 1] = {0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0};
    gamma_[0] = 0.0;
    for (int k = 1; k <= kMaxOrder; ++k) gamma_[k] = gamma_[k - 1] + 1.0 / k;
    for (int k = 0; k <= kMaxOrder; ++k) {
      alpha_[k] = (1.0 - kappa[k]) * gamma_[k];
      error_const_[k] = kappa[k] * gamma_[k] + 1.0 / (k + 1);
    }
  }

  /// Starts at (t0, x0) with order 1 and step h0.
  void start(double t0, const State& x0, double h0) {
    State f;
    sys_.rates(t0, x0, f);
    peak_ = x0.cwiseAbs();
    for (auto& d : D_) d.setZero();
    D_[0] = x0;
    D_[1] = h0 * f;
    h_ = h0;
    order_ = 1;
    equal_ = 0;
    eta_ = 1.0;
    sys_.jacobian(t0, x0, jac_);
    jac_fresh_ = true;
    have_lu_ = false;
    dense_[0] = D_[0];
    dense_[1] = D_[1];
    dense_h_ = h0;
    dense_order_ = 1;
  }

  const State& state() const { return D_[0]; }
  /// The step the next attempt() takes.
  double next_step() const { return h_; }
  /// The step the last accepted attempt() took.
  double last_step() const { return dense_h_; }
  const Counts& counts() const { return counts_; }

  /// Makes the next step h (the differences rescaled to it).
  void set_step(double h) {
    if (h == h_) return;
    rescale(h / h_);
    h_ = h;
  }

  /// One attempt at a step of next_step() from t. True if accepted: state() is then the
  /// solution at t + last_step() and interpolate() describes the step. False if rejected (the
  /// error too large, or Newton did not converge): next_step() is then shorter.
  bool attempt(double t) {
    const double t1 = t + h_;
    State pred = D_[0];
    for (int j = 1; j <= order_; ++j) pred += D_[j];
    State w;
    for (int i = 0; i < model::kStates; ++i) w[i] = tolerance_ * (floor_[i] + std::max(peak_[i], std::fabs(pred[i])));
    State psi = State::Zero();
    for (int j = 1; j <= order_; ++j) psi += gamma_[j] * D_[j];
    psi /= alpha_[order_];
    const double c = h_ / alpha_[order_];
    State y, d;
    int updates = 0;
    bool converged = false;
    for (;;) {
      if (!have_lu_ || std::fabs(c / lu_c_ - 1.0) > kReuseBand) factor(c);
      lu_scale_ = 2.0 / (1.0 + c / lu_c_);
      converged = newton(t1, pred, c, psi, w, y, d, updates);
      if (converged || jac_fresh_) break;
      sys_.jacobian(t1, pred, jac_);  // kept Jacobian of another segment of some element
      jac_fresh_ = true;
      have_lu_ = false;
    }
    if (!converged) {
      ++counts_.rejected;
      set_step(0.5 * h_);
      return false;
    }
    // Shampine & Reichelt's safety factor, lower when Newton took more updates
    const double safety = 0.9 * (2 * kNewtonMax + 1) / (2 * kNewtonMax + updates);
    const double err = norm(error_const_[order_] * d, w);
    if (!(err <= 1.0)) {
      ++counts_.rejected;
      set_step(h_ * std::max(kMinFactor, std::isfinite(err) ? safety * std::pow(err, -1.0 / (order_ + 1)) : 0.0));
      return false;
    }
    // accepted: D_(k+1) y_n = D_k y_n - D_k y_(n-1), with d = D_(k+1) y_n of the new polynomial
    ++counts_.accepted_by_order[order_];
    ++equal_;
    D_[order_ + 2] = d - D_[order_ + 1];
    D_[order_ + 1] = d;
    for (int j = order_; j >= 0; --j) D_[j] += D_[j + 1];
    peak_ = peak_.cwiseMax(D_[0].cwiseAbs());
    for (int j = 0; j <= order_; ++j) dense_[j] = D_[j];
    dense_h_ = h_;
    dense_order_ = order_;
    if (equal_ < order_ + 1) return true;
    // order and step: the one of k - 1, k, k + 1 whose error allows the longest step
    for (int i = 0; i < model::kStates; ++i) w[i] = tolerance_ * (floor_[i] + peak_[i]);
    const double inf = std::numeric_limits<double>::infinity();
    const double e_down = order_ > 1 ? norm(error_const_[order_ - 1] * D_[order_], w) : inf;
    const double e_up = order_ < max_order_ ? norm(error_const_[order_ + 1] * D_[order_ + 2], w) : inf;
    const auto growth = [&](double e, int p) { return e > 0.0 ? std::pow(e, -1.0 / p) : inf; };
    double best = growth(err, order_ + 1);
    int change = 0;
    if (growth(e_down, order_) > best) best = growth(e_down, order_), change = -1;
    if (growth(e_up, order_ + 2) > best) best = growth(e_up, order_ + 2), change = 1;
    order_ += change;
    const double ratio = std::min(kMaxFactor, safety * best);
    rescale(ratio);
    h_ *= ratio;
    return true;
  }

  /// The state at t + theta last_step() in the last accepted step (theta in [0, 1]), from
  /// the step's interpolating polynomial (Shampine & Reichelt's dense output).
  State interpolate(double theta) const {
    const double h = dense_h_, s = (theta - 1.0) * h;  // t - t_(n+1)
    State y = dense_[0];
    double p = 1.0;
    for (int j = 0; j < dense_order_; ++j) {
      p *= (s + h * j) / (h * (j + 1));
      y += p * dense_[j + 1];
    }
    return y;
  }

 private:
  static constexpr double kMinFactor = 0.2, kMaxFactor = 10.0;
  // The factorised Newton matrix I - c' J is kept while the step's c = h / alpha_k is within
  // this fraction of its c', each update then scaled by 2 / (1 + c / c') (CVODE's rule:
  // Hindmarsh et al. 2005, ACM TOMS 31, 363-396, sec. 2.1; the scaling balances the
  // iteration's contraction between the slowest and the stiffest modes)
  static constexpr double kReuseBand = 0.3;

  static double norm(const State& e, const State& w) { return e.cwiseAbs().cwiseQuotient(w).maxCoeff(); }

  void factor(double c) {
    n_.factor(jac_, c, SchurNewtonMatrix::Velocities::Zero());
    ++counts_.factorizations;
    have_lu_ = true;
    lu_c_ = c;
  }

  // the step's equation c f(y) - psi - (y - pred) = 0 by modified Newton from pred; d = y - pred
  bool newton(double t1, const State& pred, double c, const State& psi, const State& w, State& y, State& d,
              int& updates) {
    y = pred;
    d.setZero();
    double eta = std::pow(std::max(eta_, 1e-16), 0.8), last = 0.0;
    State f;
    for (int k = 0; k < kNewtonMax; ++k) {
      updates = k + 1;
      sys_.rates(t1, y, f);
      if (!f.allFinite()) return false;
      const State dy = lu_scale_ * n_.solve(c * f - psi - d);
      const double size = norm(dy, w);
      if (!std::isfinite(size)) return false;
      if (k > 0) {
        const double rate = size / last;
        // diverging, or what is left after the remaining updates would still be too large
        if (rate >= 1.0 || std::pow(rate, kNewtonMax - k) / (1.0 - rate) * size > newton_tol_) return false;
        eta = rate / (1.0 - rate);
      }
      y += dy;
      d += dy;
      if (eta * size <= newton_tol_) {
        eta_ = eta;
        jac_fresh_ = false;
        return true;
      }
      last = size;
    }
    return false;
  }

  // the differences of the same polynomial on the grid of steps `ratio` h (Shampine &
  // Reichelt 1997, sec. 2): D <- (R(ratio) U)^T D, with U = R(1) (U^2 = I)
  void rescale(double ratio) {
    const int n = order_ + 1;
    const auto r = rmatrix(ratio, n), u = rmatrix(1.0, n);
    std::array<State, kMaxOrder + 1> out;
    for (int j = 0; j < n; ++j) {
      out[j].setZero();
      for (int i = 0; i < n; ++i) {
        double ru = 0.0;
        for (int k = 0; k < n; ++k) ru += r[i][k] * u[k][j];
        out[j] += ru * D_[i];
      }
    }
    for (int j = 0; j < n; ++j) D_[j] = out[j];
    equal_ = 0;
  }

  // R(ratio)_ij = prod_(m=1..i) (m - 1 - ratio j) / m, i, j = 0..n-1 (R_0j = 1, R_i0 = 0 for i > 0)
  static std::array<std::array<double, kMaxOrder + 1>, kMaxOrder + 1> rmatrix(double ratio, int n) {
    std::array<std::array<double, kMaxOrder + 1>, kMaxOrder + 1> r{};
    for (int j = 0; j < n; ++j) r[0][j] = 1.0;
    for (int i = 1; i < n; ++i)
      for (int j = 0; j < n; ++j) r[i][j] = r[i - 1][j] * (i - 1 - ratio * j) / i;
    return r;
  }

  System& sys_;
  State floor_;
  double tolerance_, newton_tol_;
  int max_order_;
  std::array<double, kMaxOrder + 1> gamma_{}, alpha_{}, error_const_{};
  std::array<State, kMaxOrder + 3> D_{};     // the backward differences
  std::array<State, kMaxOrder + 1> dense_{};  // the last accepted step's D_0..D_k, for interpolate()
  double dense_h_ = 0.0;
  int dense_order_ = 1;
  State peak_ = State::Zero();
  double h_ = 0.0, lu_c_ = 0.0, eta_ = 1.0, lu_scale_ = 1.0;
  int order_ = 1, equal_ = 0;
  Matrix jac_ = Matrix::Zero();
  bool jac_fresh_ = false, have_lu_ = false;
  SchurNewtonMatrix n_;
  Counts counts_;
};

}  // namespace simcar::integrate
