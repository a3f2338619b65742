// FASTSIM and the strip solution of the simplified theory (contact/creep.hpp).
#include "simcar/contact/creep.hpp"

#include <algorithm>
#include <cmath>

#include "simcar/core/units.hpp"

namespace simcar::contact {

CreepForce fastsim(const Ellipse& e, double normal, double mu, double shear_modulus, const KalkerCoefficients& c,
                   double xi, double eta, double phi, int nx, int ny, Flexibility flexibility) {
  CreepForce out;
  if (normal <= 0.0 || e.a <= 0.0 || e.b <= 0.0) return out;
  nx = std::max(nx, 1);
  ny = std::max(ny, 1);
  const double a = e.a, b = e.b, g = shear_modulus;
  // Kalker 1982: the flexibilities that make FASTSIM's creep coefficients Kalker's C_ij
  double l1 = 8.0 * a / (3.0 * g * c.c11);
  double l2 = 8.0 * a / (3.0 * g * c.c22);
  double l3 = units::pi * a * std::sqrt(a / b) / (4.0 * g * c.c23);
  if (flexibility == Flexibility::weighted) {
    // Kalker 1982 eq. (11): L = (|xi| L1 + |eta| L2 + c |phi| L3) / sqrt(xi^2 + eta^2 + c^2 phi^2)
    const double cc = std::sqrt(a * b);
    const double den = std::sqrt(xi * xi + eta * eta + cc * cc * phi * phi);
    const double l = den > 0.0 ? (std::fabs(xi) * l1 + std::fabs(eta) * l2 + cc * std::fabs(phi) * l3) / den : l1;
    l1 = l2 = l3 = l;
  }
  const double p0 = 2.0 * normal / (units::pi * a * b);  // parabolic pressure's peak
  const double dy = 2.0 * b / ny;
  for (int j = 0; j < ny; ++j) {
    const double y = -b + (j + 0.5) * dy;
    const double half = a * std::sqrt(std::max(0.0, 1.0 - (y / b) * (y / b)));  // a(y)
    const double dx = 2.0 * half / nx;
    const double bound_y = 1.0 - (y / b) * (y / b);
    double px = 0.0, py = 0.0;  // traction at the leading edge: zero
    double xp = half;           // where (px, py) is
    double sx = 0.0, sy = 0.0, sm = 0.0;
    for (int k = 0; k < nx; ++k) {
      const double xm = half - (k + 0.5) * dx;  // element midpoint: slip, traction and bound there
      const double h = xp - xm;                 // dx/2 for the first element, dx after
      const double xs = 0.5 * (xp + xm);        // the slip of the step, at its middle
      // adhesion: p(x - h) = p(x) - w h / L (w = rigid slip), Kalker 1982 eq. (8)
      // (in the weighted variant l1 = l2 = l3 = L)
      double qx = px - (xi / l1 - phi * y / l3) * h;
      double qy = py - (eta / l2 + phi * xs / l3) * h;
      const double bound = mu * p0 * std::max(0.0, bound_y - (xm / a) * (xm / a));
      const double q = magnitude(qx, qy);
      if (q > bound) {  // slip: traction on the bound, in the direction of the adhesion traction
        const double s = q > 0.0 ? bound / q : 0.0;
        qx *= s;
        qy *= s;
      }
      // midpoint rule over the element
      sx += qx * dx;
      sy += qy * dx;
      sm += (xm * qy - y * qx) * dx;
      px = qx;
      py = qy;
      xp = xm;
    }
    out.fx += sx * dy;
    out.fy += sy * dy;
    out.mz += sm * dy;
  }
  return out;
}

double simplified_theory_longitudinal(const Ellipse& e, double normal, double mu, double shear_modulus, double c11,
                                      double xi, int strips) {
  if (normal <= 0.0) return 0.0;
  strips = std::max(strips, 1);
  const double a = e.a, b = e.b;
  const double l1 = 8.0 * e.a / (3.0 * shear_modulus * c11);
  const double p0 = 2.0 * normal / (units::pi * a * b);
  const double k = std::fabs(xi) / l1;
  const double dy = 2.0 * b / strips;
  double f = 0.0;
  for (int j = 0; j < strips; ++j) {
    const double y = -b + (j + 0.5) * dy;
    const double half = a * std::sqrt(std::max(0.0, 1.0 - (y / b) * (y / b)));
    if (half <= 0.0) continue;
    // strip normal force: integral of p0 (half^2 - x^2)/a^2 over x = p0 4 half^3 / (3 a^2)
    const double n_strip = p0 * 4.0 * half * half * half / (3.0 * a * a);
    const double s = std::min(1.0, k * a * a / (2.0 * mu * p0 * half));
    f += mu * n_strip * (1.0 - (1.0 - s) * (1.0 - s) * (1.0 - s)) * dy;
  }
  return xi > 0.0 ? -f : f;  // the force opposes the slip
}

}  // namespace simcar::contact
