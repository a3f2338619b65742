#pragma once
/// \file creep.hpp
/// Tangential forces of a rolling contact from its creepages: Kalker's linear theory, a cheap
/// cubic saturation of it, and Kalker's FASTSIM.
///
/// Conventions (Kalker 1990 §1.4, 2.2): a right-handed contact frame (x in the rolling
/// direction, y lateral, z = x cross y); the body rolls in +x, so material enters the contact
/// at its leading edge x = +a(y). The creepages are the rigid slip of the body relative to the
/// other, over the rolling speed: w = (xi - phi y, eta + phi x), xi and eta dimensionless,
/// phi (spin) in 1/in. Forces are those ON the body whose slip it is, so they oppose the slip:
/// linear theory F_x = -G c^2 C11 xi, F_y = -G c^2 C22 eta - G c^3 C23 phi, c = sqrt(a b).

#include <cmath>

#include "simcar/contact/hertz.hpp"
#include "simcar/core/math.hpp"

namespace simcar::contact {

/// A contact ellipse: semi-axes a (rolling direction) and b (lateral), in.
struct Ellipse {
  double a;
  double b;
};

/// Tangential force on the body, lb, and the spin moment about the contact normal, lb in.
struct CreepForce {
  double fx = 0;
  double fy = 0;
  double mz = 0;
};

/// Kalker's linear theory (Kalker 1990 §2.2; Kalker 1967). mz is not computed (0).
inline CreepForce linear_creep(const Ellipse& e, double shear_modulus, const KalkerCoefficients& c, double xi,
                               double eta, double phi) {
  const double c2 = e.a * e.b;
  const double c3 = c2 * std::sqrt(c2);
  return {-shear_modulus * c2 * c.c11 * xi, -shear_modulus * (c2 * c.c22 * eta + c3 * c.c23 * phi), 0.0};
}

/// Saturation of the linear force by the cubic of Shen, Hedrick and Elkins (1983, "A
/// comparison of alternative creep force models for rail vehicle dynamic analysis", Proc.
/// 8th IAVSD Symposium), i.e. the Johnson-Vermeulen law: with beta = |F_lin|/(mu N),
/// |F| = mu N (beta - beta^2/3 + beta^3/27) for beta < 3, mu N beyond; direction of F_lin.
/// It equals the exact strip solution of Kalker's simplified theory, 1 - (1 - beta/3)^3.
inline CreepForce cubic_saturation(const CreepForce& lin, double mu_normal) {
  const double f = magnitude(lin.fx, lin.fy);
  if (f <= 0.0 || mu_normal <= 0.0) return {0.0, 0.0, 0.0};
  const double beta = f / mu_normal;
  const double ratio = beta < 3.0 ? 1.0 - beta / 3.0 + beta * beta / 27.0 : 1.0 / beta;  // |F| / |F_lin|
  return {lin.fx * ratio, lin.fy * ratio, 0.0};
}

/// FASTSIM's flexibility: three separate L1, L2, L3 (each creepage alone reproduces the linear
/// theory; the variant CONTACT calls M=3), or Kalker's single weighted L of 1982.
enum class Flexibility { three, weighted };

/// Kalker's FASTSIM (J. J. Kalker, "A fast algorithm for the simplified theory of rolling
/// contact", Vehicle System Dynamics 11 (1982) 1-13): Winkler flexibilities
/// L1 = 8a/(3 G C11), L2 = 8a/(3 G C22), L3 = pi a sqrt(a/b)/(4 G C23); parabolic pressure
/// p = 2N/(pi a b) (1 - x^2/a^2 - y^2/b^2); traction bound mu p. Discretised in `ny` strips of
/// equal width and `nx` elements per strip from the leading edge; tractions and the bound at
/// the element midpoints, forces by the midpoint rule (simcar's layout; a traction linear in
/// x is integrated exactly, and the bound is never taken at the trailing edge where it is
/// zero). No allocation. N <= 0 gives zero force.
CreepForce fastsim(const Ellipse& e, double normal, double mu, double shear_modulus, const KalkerCoefficients& c,
                   double xi, double eta, double phi, int nx = 20, int ny = 20,
                   Flexibility flexibility = Flexibility::three);

/// The exact solution of Kalker's simplified theory for pure longitudinal creepage xi (one
/// flexibility L1, parabolic pressure): each strip carries mu N_strip (1 - (1 - s)^3) with
/// s = min(1, |xi| a^2 / (2 L1 mu p0 a(y))), integrated over y by the midpoint rule on
/// `strips` strips. The reference FASTSIM converges to (derived in docs/contact.md).
double simplified_theory_longitudinal(const Ellipse& e, double normal, double mu, double shear_modulus, double c11,
                                      double xi, int strips = 4000);

}  // namespace simcar::contact
