#pragma once
/// \file approximate.hpp
/// The approximate wheel/rail law of SIMCAR (§3.3): linear creep on the tread with saturation
/// in the direction of slip, an extra flange force that is a function of the distance beyond
/// flange contact, and a yaw moment from the longitudinal creep (tread) or from the heuristic
/// longitudinal creep of the non-flanging wheel (flange contact).
///
/// Conventions (as the report's F_yAi, T_zAi, which enter the truck equations with a minus):
/// every force and moment here is what the wheel exerts ON THE RAIL. Lateral y is positive
/// toward the left rail, yaw psi positive nose-left (x forward, z up). y and psi are the
/// wheelset's position and yaw relative to the track centreline and tangent; psi_dot is the
/// yaw rate relative to the track frame including the curve's v/R (App. B.3.1).
///
/// All functions are pure, allocation-free and continuous in their arguments.

#include <algorithm>
#include <cmath>
#include <limits>

#include "simcar/core/math.hpp"
#include "simcar/params/vehicle.hpp"
#include "simcar/params/wheelrail.hpp"

namespace simcar::wheelrail {

/// §3.3.1 Nadal's limit L/V = (tan d - mu)/(1 + mu tan d) for a flanging wheel in full slip.
inline double nadal_ratio(double mu, double flange_angle_rad) {
  const double t = std::tan(flange_angle_rad);
  return (t - mu) / (1.0 + mu * t);
}

/// §3.3.1 Maximum of the extra flange force per unit vertical load,
/// mu + Nadal = (1 + mu^2) tan d / (1 + mu tan d): with the saturated tread force (mu V)
/// acting against it, the net flanging-wheel force is Nadal's limit (a reading, docs/components.md).
inline double flange_force_cap_ratio(double mu, double flange_angle_rad) {
  const double t = std::tan(flange_angle_rad);
  return (1.0 + mu * mu) * t / (1.0 + mu * t);
}

/// §3.3.3 The axle P/W of the more exact models in the limit of large negative angle of
/// attack while flanging: (2 mu + (1 - mu^2) tan d)/(1 - mu tan d). Only meaningful while
/// mu tan d < 1; returns +infinity otherwise. Not part of SIMCAR's law (which is symmetric in
/// psi); given for comparison (23.8 at mu = 0.375, d = 67 deg).
inline double nadal_negative_angle_axle_ratio(double mu, double flange_angle_rad) {
  const double t = std::tan(flange_angle_rad);
  const double den = 1.0 - mu * t;
  if (den <= 0.0) return std::numeric_limits<double>::infinity();
  return (2.0 * mu + (1.0 - mu * mu) * t) / den;
}

/// Constants of the law for one vehicle and wheel/rail pair, computed once (not in the hot
/// path). Units: in, lb, rad.
struct Law {
  double alpha_over_r0;     ///< alpha / R_0, 1/in
  double half_contact;      ///< B, in
  double r0;                ///< R_0, in
  double f11;               ///< F11, lb
  double f22;               ///< F22 at V_static, lb
  double mu;                ///< friction coefficient
  double k_lead;            ///< K_LEAD, lb/in
  double v_static;          ///< V_static, lb
  double flange_cap_ratio;  ///< (1 + mu^2) tan d / (1 + mu tan d)
  /// Rails that yield (WheelRailParams::rail_restraint_*): in/lb, in and the knee, lb; slope 0
  /// is rigid.
  double rail_slope = 0, rail_offset = 0, rail_knee = 0;
  /// d_y, in: the lead distance of Fig. 3.3-5. **Reading** (docs/components.md): the length of the flange
  /// force ramp at static load, flange_cap_ratio V_static / K_LEAD (0.0469 in at mu 0.375).
  double lead_distance;
};

/// Builds the law's constants from parameters already validated, with the car's derived values
/// (model::make_model's path: one validate and one derive per model).
inline Law make_law(const VehicleParams& vp, const WheelRailParams& wp, const DerivedVehicle& derived) {
  Law law{};
  law.alpha_over_r0 = wp.cone_angle / vp.wheel_radius;
  law.half_contact = vp.half_contact_distance;
  law.r0 = vp.wheel_radius;
  law.f11 = wp.longitudinal_creep_coefficient;
  law.f22 = wp.lateral_creep_coefficient;
  law.mu = wp.friction;
  law.k_lead = wp.flange_lead_stiffness;
  law.v_static = derived.static_wheel_load;
  const double delta = units::deg_to_rad(wp.flange_angle_deg);
  law.flange_cap_ratio = flange_force_cap_ratio(wp.friction, delta);
  law.lead_distance = law.flange_cap_ratio * law.v_static / law.k_lead;
  law.rail_slope = wp.rail_restraint_slope_in_per_kip / 1000.0;
  law.rail_offset = wp.rail_restraint_offset_in;
  law.rail_knee = law.rail_slope > 0.0 ? law.rail_offset / law.rail_slope : 0.0;
  return law;
}

/// Builds the law's constants; validates both parameter sets first.
inline Law make_law(const VehicleParams& vp, const WheelRailParams& wp) {
  validate(vp);
  validate(wp);
  return make_law(vp, wp, derive(vp));
}

/// §3.3.1 tread creepages of a wheelset. `longitudinal` is alpha y / r0 + B psi_dot / v,
/// the right wheel's nu_x (the left wheel's is its negative); `lateral` is nu_y = y_dot/v - psi,
/// the same on both wheels. v > 0, in/s.
struct Creepage {
  double longitudinal;
  double lateral;
};
inline Creepage tread_creepage(const Law& law, double y, double psi, double y_dot, double psi_dot, double v) {
  return {law.alpha_over_r0 * y + law.half_contact * psi_dot / v, y_dot / v - psi};
}

/// Share of the slip in direction `own`: |own| / sqrt(own^2 + other^2), the |C_y| or |C_x|
/// of §3.3.1/§3.3.2 (1 when both creepages vanish, where the force it bounds is zero anyway).
inline double direction_cosine(double own, double other) {
  const double n = magnitude(own, other);
  return n > 0.0 ? std::min(1.0, std::fabs(own) / n) : 1.0;
}

/// §3.3.1 lateral tread force of one wheel on the rail, lb:
/// F_y = sign(nu_y) min(|F22 R^(2/3) nu_y|, |C_y| mu V), R = V / V_static.
/// **Reading** (docs/components.md): the linear law is cut off at the friction bound, no blending.
/// `nu_x` is the longitudinal creepage that sets the slip direction. V is clamped at 0 (lift).
inline double lateral_tread_force(const Law& law, double nu_x, double nu_y, double vertical_load) {
  const double v = std::max(vertical_load, 0.0);
  const double ratio = v / law.v_static;
  const double linear = law.f22 * cube_root(ratio * ratio) * nu_y;
  const double bound = direction_cosine(nu_y, nu_x) * law.mu * v;
  return std::copysign(std::min(std::fabs(linear), bound), nu_y);
}

/// §3.3.1 Fig. 3.3-1 extra flange force (magnitude), lb: min(K_LEAD LAP, cap V); the force
/// acts outward on the flanged rail. LAP <= 0 (no contact) gives 0. V clamped at 0.
/// With rails that yield (Law::rail_slope > 0), LAP is measured from the undeflected rail and
/// the rail head deflects under the wheel's whole outward force, the flange force F plus the
/// tread's outward part T: delta = max(0, slope (F + T) - offset) (Fig. 2.4-6), in series with
/// the contact, K_LEAD (LAP - delta) = F. So F = K_LEAD LAP below the knee and
/// (LAP + offset - slope T) / (1/K_LEAD + slope) above it (continuous at the knee).
inline double flange_force(const Law& law, double lap, double vertical_load, double tread_outward = 0.0) {
  if (lap <= 0.0) return 0.0;
  const double v = std::max(vertical_load, 0.0);
  double f = law.k_lead * lap;
  if (law.rail_slope > 0.0 && f + tread_outward > law.rail_knee)
    f = (lap + law.rail_offset - law.rail_slope * tread_outward) / (1.0 / law.k_lead + law.rail_slope);
  return std::min(f, law.flange_cap_ratio * v);
}

/// Fig. 2.4-6: the lateral deflection of a rail that yields under an outward force, in (0 for
/// rigid rails).
inline double rail_head_deflection(const Law& law, double outward_force) {
  return law.rail_slope > 0.0 ? std::max(0.0, law.rail_slope * outward_force - law.rail_offset) : 0.0;
}

/// §3.3.2 F_M: factor between 0 and 1 on the saturated yaw moment, zero when either wheel is
/// unloaded, 1 at equal static loads (Fig. 3.3-2, lost). **Reading**: F_M = clamp(min(R_L, R_R),
/// 0, 1). With the axle load at 2 V_static this is the 1 - |1 - R| of the flanging
/// (or lighter) wheel; it does not reduce the moment when both wheels are loaded above static.
inline double moment_factor(double load_left, double load_right, double v_static) {
  const double r = std::min(load_left, load_right) / v_static;
  return std::clamp(r, 0.0, 1.0);
}

/// §3.3.2 tread yaw moment of a wheelset on the rails, lb in:
/// T_z = sign(nu_x) min(|2B F11 nu_x|, F_M 2B |C_x| mu V_static), C_x from (nu_x, nu_y).
inline double tread_yaw_moment(const Law& law, const Creepage& c, double f_m) {
  const double two_b = 2.0 * law.half_contact;
  const double linear = two_b * law.f11 * c.longitudinal;
  const double bound = f_m * two_b * direction_cosine(c.longitudinal, c.lateral) * law.mu * law.v_static;
  return std::copysign(std::min(std::fabs(linear), bound), c.longitudinal);
}

/// §3.3.2 heuristic longitudinal creepage of the non-flanging wheel in flange contact:
/// nu_x = (LAP/d_y)^0.3 (0.0042 + 1.636 LAP/R_0). **Reading**: not capped past d_y.
inline double flange_creepage(const Law& law, double lap) {
  if (lap <= 0.0) return 0.0;
  return std::pow(lap / law.lead_distance, 0.3) * (0.0042 + 1.636 * lap / law.r0);
}

/// §3.3.2 flanging yaw moment magnitude, lb in: T_flz = mu F_M c_flx 2B V_static,
/// c_flx = nu_x / sqrt(nu_x^2 + nu_y^2) with nu_x the heuristic creepage above.
inline double flange_yaw_moment(const Law& law, double lap, double nu_y, double f_m) {
  const double nu_x = flange_creepage(law, lap);
  if (nu_x <= 0.0) return 0.0;
  return law.mu * f_m * direction_cosine(nu_x, nu_y) * 2.0 * law.half_contact * law.v_static;
}

/// The wheelset's kinematic state relative to the track and the loads it carries.
struct WheelsetState {
  double y = 0;               ///< lateral position relative to the track centreline, in (+ left)
  double psi = 0;             ///< yaw relative to the track tangent, rad (+ nose left)
  double y_dot = 0;           ///< lateral velocity, in/s
  double psi_dot = 0;         ///< yaw rate relative to the track frame incl. v/R, rad/s
  double speed = 0;           ///< v, in/s, > 0
  double load_left = 0;       ///< V of the left wheel, lb
  double load_right = 0;      ///< V of the right wheel, lb
  double semi_clearance = 0;  ///< CR_i, in: |y| at which a flange touches
};

/// Forces and moment of both wheels of one wheelset on the rails (§3.3.3).
struct WheelsetForces {
  double force_left = 0;     ///< lateral force of the left wheel on the left rail, lb (+ left)
  double force_right = 0;    ///< lateral force of the right wheel on the right rail, lb (+ left)
  double flange_left = 0;    ///< flange force part of force_left (>= 0, outward), lb
  double flange_right = 0;   ///< flange force part of force_right (magnitude, outward = -y), lb
  double overlap_left = 0;   ///< LAP of the left wheel (distance beyond flange contact), in; <= 0 off
  double overlap_right = 0;  ///< LAP of the right wheel, in; <= 0 off
  double yaw_moment = 0;     ///< axle yaw moment on the rails, lb in (+ as T_zAi)
  Creepage creepage{};       ///< tread creepages (right wheel's nu_x)
  int flanging = 0;          ///< +1 left flange in contact, -1 right, 0 tread only
  /// Rails that yield: the flanged rail head's deflection in the dynamics, in (0 rigid); the
  /// overlap of the flanging wheel is then beyond the deflected head.
  double rail_deflection_left = 0, rail_deflection_right = 0;
  /// Net axle lateral force P, lb.
  double net_force() const { return force_left + force_right; }
};

/// §3.3.3 net force and moment of a wheelset. In tread contact both wheels carry the
/// saturated linear creep force and the axle the tread moment. In flange contact (|y| > CR):
/// the flanging wheel adds the flange force; the non-flanging wheel's slip direction turns
/// toward the heuristic longitudinal creepage (which lowers its lateral force, Fig. 3.3-4);
/// the axle moment turns to the flanging moment, whose sign steers the wheelset back toward
/// the centreline.
/// **Reading** (docs/components.md, the jump the report leaves at LAP = 0): over the first d_y of
/// overlap, s = LAP/d_y, the non-flanging wheel's |nu_x| and the axle moment are blended
/// linearly from their tread values to the flange law, (1-s) tread + s flange; past d_y the
/// flange law holds alone. Every output is then continuous in y.
inline WheelsetForces wheelset_forces(const Law& law, const WheelsetState& w) {
  WheelsetForces out;
  const Creepage c = tread_creepage(law, w.y, w.psi, w.y_dot, w.psi_dot, w.speed);
  out.creepage = c;
  out.overlap_left = w.y - w.semi_clearance;
  out.overlap_right = -w.y - w.semi_clearance;
  const double f_m = moment_factor(w.load_left, w.load_right, law.v_static);
  const double tread_nu_x = std::fabs(c.longitudinal);
  const double tread_moment = tread_yaw_moment(law, c, f_m);

  const double raw_lap = std::max(out.overlap_left, out.overlap_right);
  if (raw_lap <= 0.0) {
    out.force_left = lateral_tread_force(law, tread_nu_x, c.lateral, w.load_left);
    out.force_right = lateral_tread_force(law, tread_nu_x, c.lateral, w.load_right);
    out.yaw_moment = tread_moment;
    return out;
  }

  // flange contact: side = +1 left wheel flanging, -1 right
  const int side = out.overlap_left > 0.0 ? +1 : -1;
  out.flanging = side;
  const double load_flanging = side > 0 ? w.load_left : w.load_right;
  const double load_other = side > 0 ? w.load_right : w.load_left;
  const double tread_flanging = lateral_tread_force(law, tread_nu_x, c.lateral, load_flanging);
  const double flange = flange_force(law, raw_lap, load_flanging, side * tread_flanging);
  // rails that yield: the contact's overlap is beyond the deflected rail head
  const double deflection = rail_head_deflection(law, flange + side * tread_flanging);
  const double lap = raw_lap - deflection;
  (side > 0 ? out.overlap_left : out.overlap_right) = lap;
  (side > 0 ? out.rail_deflection_left : out.rail_deflection_right) = deflection;
  const double s = std::min(lap / law.lead_distance, 1.0);
  const double nu_x_flange = flange_creepage(law, lap);
  const double nonflanging_nu_x = (1.0 - s) * tread_nu_x + s * nu_x_flange;
  const double f_flanging = tread_flanging + side * flange;
  const double f_other = lateral_tread_force(law, nonflanging_nu_x, c.lateral, load_other);
  const double flange_moment = side * flange_yaw_moment(law, lap, c.lateral, f_m);
  out.yaw_moment = (1.0 - s) * tread_moment + s * flange_moment;
  if (side > 0) {
    out.force_left = f_flanging;
    out.force_right = f_other;
    out.flange_left = flange;
  } else {
    out.force_right = f_flanging;
    out.force_left = f_other;
    out.flange_right = flange;
  }
  return out;
}

}  // namespace simcar::wheelrail
