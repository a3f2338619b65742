#pragma once
/// \file newton_matrix.hpp
/// The Newton matrix of an implicit stage of the adaptive steps (TR-BDF2, simulate.cpp), solved
/// by its Schur complement on the 16 velocities.
///
/// States are interleaved, x = (q_0, v_0, q_1, v_1, ...), and the model Jacobian J = dx'/dx has
/// the rows of x' = v at every position row: J(2k, .) = e_(2k+1) (model::jacobian). The stage
/// matrix N (stage step hd) has
///   on every position row:        dq_k - hd dv_k                          = r_q,k
///   on a differential velocity row: dv_k - hd (A_k dq + B_k dv)            = r_v,k
///   on an algebraic velocity row:   sigma_k (A_k dq + B_k dv)              = r_v,k
/// with A = dv'/dq and B = dv'/dv the velocity rows of J, and sigma_k the scale of an algebraic
/// row (reduced-newton's massless trucks: the scaled truck force Q_k = m_k v'_k). The position
/// rows give dq = r_q + hd dv, so the velocity rows are
///   differential: (I - hd (B + hd A))_k dv = r_v,k + hd A_k r_q,
///   algebraic:    sigma_k (B + hd A)_k dv   = r_v,k - sigma_k A_k r_q,
/// a 16 x 16 system: an eighth of the 32 x 32 LU's work to factorise, a quarter to solve, for
/// the same solution.

#include <Eigen/Dense>

#include "simcar/model/state.hpp"

namespace simcar::integrate {

class SchurNewtonMatrix {
 public:
  using Velocities = Eigen::Matrix<double, model::kDof, 1>;
  using Matrix = Eigen::Matrix<double, model::kStates, model::kStates>;

  /// Factorises N for the Jacobian `jac`, stage step `hd` and each velocity row's scale
  /// `sigma` (0: a differential row; > 0: an algebraic row of that scale).
  void factor(const Matrix& jac, double hd, const Velocities& sigma) {
    Eigen::Matrix<double, model::kDof, model::kDof> schur;
    for (int k = 0; k < model::kDof; ++k) {
      const bool algebraic = sigma[k] > 0.0;
      for (int j = 0; j < model::kDof; ++j) {
        const double a = jac(2 * k + 1, 2 * j), g = jac(2 * k + 1, 2 * j + 1) + hd * a;
        schur(k, j) = algebraic ? sigma[k] * g : -hd * g;
        a_rq_(k, j) = algebraic ? -sigma[k] * a : hd * a;
      }
      if (!algebraic) schur(k, k) += 1.0;
    }
    lu_.compute(schur);
    hd_ = hd;
  }

  /// The stage step of the last factor().
  double hd() const { return hd_; }

  /// N^-1 r
  model::State solve(const model::State& r) const {
    Velocities rq, rv;
    for (int k = 0; k < model::kDof; ++k) {
      rq[k] = r[2 * k];
      rv[k] = r[2 * k + 1];
    }
    const Velocities dv = lu_.solve(rv + a_rq_ * rq);
    model::State out;
    for (int k = 0; k < model::kDof; ++k) {
      out[2 * k] = rq[k] + hd_ * dv[k];
      out[2 * k + 1] = dv[k];
    }
    return out;
  }

  /// The whole 32 x 32 N this stands for (to check it against).
  static Matrix dense(const Matrix& jac, double hd, const Velocities& sigma) {
    Matrix n;
    for (int i = 0; i < model::kStates; ++i) {
      const int k = i / 2;
      if (i % 2 == 1 && sigma[k] > 0.0) {
        n.row(i) = sigma[k] * jac.row(i);
      } else {
        n.row(i) = -hd * jac.row(i);
        n(i, i) += 1.0;
      }
    }
    return n;
  }

 private:
  Eigen::PartialPivLU<Eigen::Matrix<double, model::kDof, model::kDof>> lu_;
  Eigen::Matrix<double, model::kDof, model::kDof> a_rq_;  // the r_q coefficients of the right-hand side
  double hd_ = 0;
};

}  // namespace simcar::integrate
