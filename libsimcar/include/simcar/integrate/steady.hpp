#pragma once
/// \file steady.hpp
/// Steady curving as an equilibrium (§5.2.1: each dynamic run starts from steady curving):
/// all rates zero, Q(q, 0, u) = 0 solved for the 16 coordinates by damped Newton. Solved, not
/// waited for. At zero rates the centreplate and snubbers carry no moment or force (their
/// characteristics pass through zero), so the solution is the one reached from rest.

#include <array>

#include "simcar/model/vehicle.hpp"

namespace simcar::integrate {

struct SteadyState {
  model::State x;  ///< the equilibrium (rates zero)
  int iterations = 0;
  double residual = 0;  ///< max |Q_k| / (linear stiffness_k), in or rad
};

/// The steady solver's constants, in one place (as NewtonOptions for the integrator). The
/// solver walks pseudo-time by implicit Euler steps of length dtau, each solved by Newton with a
/// finite-difference Jacobian, a trust region and backtracking; dtau doubles after a converged
/// step and falls by 4 after a failed one.
struct SteadyOptions {
  /// Newton iterations, in units of 10 per first pseudo step tried (the budget of each try).
  int max_iterations = 200;
  int max_pseudo_steps = 400;          ///< per first pseudo step tried
  int max_newton_per_pseudo_step = 100;
  /// the first pseudo steps tried, s, one after another when the continuation stalls at a
  /// saturation knee
  std::array<double, 4> first_pseudo_steps{1e-3, 1e-4, 1e-2, 3e-4};
  double fd_step = 1e-7;           ///< finite-difference step, relative to dtau max(1, |q_j|)
  double trust_length_in = 0.02;   ///< most displacement per Newton iteration (lateral, vertical), in
  double trust_angle_rad = 5e-4;   ///< most rotation per Newton iteration, rad
  int max_backtracks = 20;         ///< halvings of the step while |r| does not fall
  double step_converged = 1e-11;   ///< a Newton step below this (in or rad) has converged
  double moved_converged = 1e-9;   ///< a pseudo step moving the car less than this (in or rad) ...
  double residual_converged = 1e-6;  ///< ... with the static residual below this (in or rad): done
};

/// Throws NumericalError when Newton does not converge within the options' budget.
SteadyState solve_steady(const model::Model& m, const model::InputVector& u, const SteadyOptions& options = {});

}  // namespace simcar::integrate
