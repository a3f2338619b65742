#pragma once
/// \file linear.hpp
/// The report's state equation x' = F x + D f(x, u) + G u (App. B.4.1) derived from the
/// assembly of model/vehicle.hpp: F and G hold every element at its slope about the static
/// balanced equilibrium on tangent track (the linear model), D distributes the connection
/// forces, and f is each connection force less its linear part. The identity is exact (tested).

#include <Eigen/Core>

#include "simcar/model/vehicle.hpp"

namespace simcar::model {

using ConnectionSquare = Eigen::Matrix<double, kConnections, kConnections>;

/// The linear part of the connection forces, f_lin = K l + B l' (slopes at the static point):
/// K_Y, B_Y; K_Z/2, B_Z/2; K_XXR; T_CP/D_CP; K_ZT; and per axle the linear creep law
/// P = 2 F22 (y'/v - psi), M = 2B F11 (alpha y / r0 + B psi'/v) (§3.3.1, §3.3.2).
struct ConnectionSlopes {
  ConnectionSquare stiffness = ConnectionSquare::Zero();
  ConnectionSquare damping = ConnectionSquare::Zero();
};
ConnectionSlopes linear_slopes(const Model& m);

struct Linearization {
  Eigen::Matrix<double, kStates, kStates> F;
  Eigen::Matrix<double, kStates, kConnections> D;
  Eigen::Matrix<double, kStates, kInputs> G;
};
/// F, D and G (state order of App. C.5).
Linearization linearize(const Model& m);

/// f of the state equation: each connection force of an evaluated `d` less its linear part.
ConnectionVector nonlinear_part(const ConnectionSlopes& s, const Data& d);

}  // namespace simcar::model
