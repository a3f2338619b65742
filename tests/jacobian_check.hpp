#pragma once
// model::jacobian against central differences of the whole model, column by column, for the
// tests of both wheel/rail laws (test_integrate.cpp, test_profile_law_vehicle.cpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "simcar/model/vehicle.hpp"

namespace simcar::testing {

// Checks every column of J(x, u) that has a derivative and returns how many it checked. A central
// difference across an element's knee is no derivative: such columns (one-sided differences
// disagree by more than 1e-3 of the column's scale) are skipped. 1e-3: the wheel/rail part of J is
// a forward difference (error of order fd_step times the law's curvature, large near flange
// contact); an error of the chain rule would be of order 1.
inline int check_jacobian_columns(const model::Model& m, const model::State& x, const model::InputVector& u,
                                  int trial) {
  model::Data d;
  model::StateMatrix J;
  model::jacobian(m, x, u, d, J);
  model::State r0;
  model::derivative(m, x, u, d, r0);
  int checked = 0;
  for (int j = 0; j < model::kStates; ++j) {
    const double h = 1e-6 * std::max(j % 2 == 0 ? 1e-2 : 1.0, std::fabs(x[j]));
    model::State xp = x, xm = x, rp, rm;
    xp[j] += h;
    xm[j] -= h;
    model::derivative(m, xp, u, d, rp);
    model::derivative(m, xm, u, d, rm);
    const model::State fd = (rp - rm) / (2.0 * h);
    const model::State fwd = (rp - r0) / h, bwd = (r0 - rm) / h;
    const double scale = fd.cwiseAbs().maxCoeff() + 1e-6;
    if ((fwd - bwd).cwiseAbs().maxCoeff() > 1e-3 * scale) continue;
    INFO("trial " << trial << ", column " << j);
    CHECK((J.col(j) - fd).cwiseAbs().maxCoeff() <= 1e-3 * scale);
    ++checked;
  }
  return checked;
}

}  // namespace simcar::testing
