// Steady curving equilibrium: see simcar/integrate/steady.hpp.
//
// Method: pseudo-transient continuation with the car's own damping. Implicit Euler steps of
// growing length dtau on the massless system, Q(q_n+1, (q_n+1 - q_n)/dtau, u) = 0, each solved
// by Newton; as dtau grows the step becomes Newton on the static equations Q(q, 0, u) = 0.
// A plain Newton iteration on Q(q, 0, u) cycles here: the creep forces make the static
// Jacobian unsymmetric and indefinite, and the characteristics saturate. Following the
// damped physics converges wherever the steady motion is stable.
#include "simcar/integrate/steady.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "simcar/core/error.hpp"
#include "simcar/model/linear.hpp"

namespace simcar::integrate {

using model::Coords;
using model::kDof;

namespace {
Coords residual(const model::Model& m, const Coords& q, const Coords& qd, const model::InputVector& u, model::Data& d) {
  model::State x;
  for (int k = 0; k < kDof; ++k) {
    x[2 * k] = q[k];
    x[2 * k + 1] = qd[k];
  }
  model::evaluate(m, x, u, d);
  return d.generalized_force;
}
}  // namespace

SteadyState solve_steady(const model::Model& m, const model::InputVector& u, const SteadyOptions& o) {
  // residuals scaled by the linear model's diagonal stiffness, so that they read in in or rad
  const model::Linearization lin = model::linearize(m);
  Coords scale;
  for (int k = 0; k < kDof; ++k) {
    const double kk = std::fabs(lin.F(2 * k + 1, 2 * k)) * m.mass[k];
    scale[k] = kk > 0.0 ? 1.0 / kk : 1.0;
  }
  model::Data d;
  // initial guess: each truck square and aligned with the track at its centre (psi_T =
  // gamma_T = kappa X_T), the car's body on the chord
  Coords q = Coords::Zero();
  const double kappa = u[model::u_truck_yaw] / m.vehicle.truck_semi_spacing;
  for (int t = 0; t < 2; ++t) {
    q[model::truck_yaw(t)] = kappa * m.truck_x[t];
    q[model::truck_sideframe_yaw(t)] = kappa * m.truck_x[t];
  }
  const Coords guess = q;
  Coords limit = Coords::Constant(o.trust_angle_rad);
  for (int k : {model::body_lateral, model::body_vertical, model::truck_a_lateral, model::truck_b_lateral})
    limit[k] = o.trust_length_in;
  SteadyState out;
  int newton_total = 0;
  // the path of the continuation can stall at a saturation knee; start again with a
  // different first pseudo step before giving up
  for (double dtau0 : o.first_pseudo_steps) {
    q = guess;
    double dtau = dtau0;  // s
    const int budget = newton_total + 10 * o.max_iterations;
    for (int pseudo = 0; pseudo < o.max_pseudo_steps && newton_total < budget; ++pseudo) {
      // one implicit Euler step of length dtau, by Newton
      const Coords q0 = q;
      Coords qn = q;
      bool converged = false;
      for (int it = 0; it < o.max_newton_per_pseudo_step; ++it, ++newton_total) {
        const Coords r = residual(m, qn, (qn - q0) / dtau, u, d).cwiseProduct(scale);
        Eigen::Matrix<double, kDof, kDof> J;
        for (int j = 0; j < kDof; ++j) {
          const double h = o.fd_step * dtau * std::max(1.0, std::fabs(qn[j]));
          Coords qp = qn;
          qp[j] += h;
          J.col(j) = (residual(m, qp, (qp - q0) / dtau, u, d).cwiseProduct(scale) - r) / h;
        }
        Coords step = J.partialPivLu().solve(-r);
        // trust region: at most 0.02 in of displacement or 0.5 mrad of rotation per iteration
        // by default (the clearances and saturation knees are that small), then backtrack on |r|
        const double ratio = step.cwiseAbs().cwiseQuotient(limit).maxCoeff();
        if (ratio > 1.0) step /= ratio;
        double lambda = 1.0;
        for (int b = 0; b < o.max_backtracks; ++b, lambda *= 0.5) {
          const Coords qt = qn + lambda * step;
          if (residual(m, qt, (qt - q0) / dtau, u, d).cwiseProduct(scale).norm() < (1.0 - 1e-4 * lambda) * r.norm())
            break;
        }
        step *= lambda;
        if (!step.allFinite()) break;
        qn += step;
        if (step.lpNorm<Eigen::Infinity>() < o.step_converged) {
          converged = true;
          break;
        }
      }
      if (!converged || !qn.allFinite()) {
        dtau *= 0.25;
        if (dtau < 1e-9) break;
        continue;
      }
      const double moved = (qn - q0).lpNorm<Eigen::Infinity>();
      q = qn;
      dtau = std::min(dtau * 2.0, 1e8);
      const Coords static_r = residual(m, q, Coords::Zero(), u, d).cwiseProduct(scale);
      out.iterations = newton_total;
      out.residual = static_r.lpNorm<Eigen::Infinity>();
      // converged: the pseudo-time steps no longer move the car (1e-9 in or rad) and the static
      // residual is below 1e-6 in or rad (at a saturation knee it may not fall further)
      if (moved < o.moved_converged && out.residual < o.residual_converged) {
        out.x = model::State::Zero();
        for (int k = 0; k < kDof; ++k) out.x[2 * k] = q[k];
        return out;
      }
    }
  }
  const Coords r = residual(m, q, Coords::Zero(), u, d).cwiseProduct(scale);
  int worst = 0;
  r.cwiseAbs().maxCoeff(&worst);
  throw NumericalError("steady curving: no equilibrium found after " + std::to_string(newton_total) +
                       " Newton iterations (largest residual " + detail::format_number(r.cwiseAbs().maxCoeff()) +
                       " in the equation of coordinate " + std::to_string(worst + 1) + ")");
}

}  // namespace simcar::integrate
