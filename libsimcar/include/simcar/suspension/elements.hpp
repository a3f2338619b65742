#pragma once
/// \file elements.hpp
/// The suspension nonlinearities of App. B.3 (docs/components.md), each a pure function of its local
/// coordinate. Figures B.3-1 to B.3-7 are lost; the shapes are read from the parameter list
/// of App. C.4, as marked.
///
/// Sign conventions (frame x forward, y left, z up; roll + left side up; yaw + nose left):
/// every element returns the force or moment that acts on the car body side of the element in
/// the negative direction of its local coordinate, i.e. the report's F_yA, F_zA, T_xA, T_zA,
/// T_RA, which enter the body equations with a minus (App. B.2). A positive local coordinate
/// gives a positive (restoring) value.
///   lateral:  y_local  = body at the centreplate minus the truck's lateral coordinate y_T, in (App. B.3.2;
///             the bolster moves laterally with the body: this is its shift on the side frames)
///   vertical: z_local  = extension of one spring group from static, in (App. B.3.3)
///   roll:     phi_R    = body roll minus bolster roll, rad (App. B.3.4)
///   yaw:      psi_local_dot = body minus bolster yaw rate, rad/s (App. B.3.5)
///   tram:     psi_rel  = wheelset (bolster) yaw minus sideframe yaw, rad (App. B.3.6)

#include "simcar/params/vehicle.hpp"
#include "simcar/core/piecewise.hpp"

namespace simcar::suspension {

/// Constants of all elements of one truck, computed once from the parameters.
struct Elements {
  double k_y, gib_clearance, k_2y, b_y;                            // lateral (per truck)
  double k_z_side, k_2z_side, travel_to_solid, static_deflection;  // vertical, per side
  double snubber_slope_side, snubber_up, snubber_down;             // snubber, per side
  double k_roll, mom_1, mom_2, phi_1, phi_3;                       // body/bolster roll
  double centerplate_moment, centerplate_rate;                     // centreplate friction
  double k_tram, tram_clearance, k_tram_2;                         // tramming
};

/// From parameters already validated, with their derived values (model::make_model's path:
/// one validate and one derive per model).
inline Elements make_elements(const VehicleParams& p, const DerivedVehicle& d) {
  Elements e{};
  e.k_y = p.lateral_stiffness;
  e.gib_clearance = p.gib_clearance;
  e.k_2y = p.lateral_stiffness_on_gib;
  e.b_y = p.lateral_damping;
  e.k_z_side = 0.5 * p.vertical_stiffness;
  e.k_2z_side = 0.5 * p.vertical_stiffness_solid;
  e.travel_to_solid = p.spring_travel_to_solid;
  e.static_deflection = p.spring_static_deflection;
  e.snubber_slope_side = 0.5 * p.snubber_slope;
  e.snubber_up = p.snubber_friction_up;
  e.snubber_down = p.snubber_friction_down;
  e.k_roll = p.roll_contact_stiffness;
  e.mom_1 = d.roll_moment_centerplate;
  e.mom_2 = d.roll_moment_sidebearer;
  e.phi_1 = d.roll_angle_centerplate;
  e.phi_3 = d.roll_angle_clearance;
  e.centerplate_moment = p.centerplate_friction_moment;
  e.centerplate_rate = p.centerplate_free_rate;
  e.k_tram = p.tram_stiffness;
  e.tram_clearance = p.tram_clearance_angle;
  e.k_tram_2 = p.tram_stiffness_after_clearance;
  return e;
}

/// Validates the parameters, derives their values, then builds the elements.
inline Elements make_elements(const VehicleParams& p) {
  validate(p);
  return make_elements(p, derive(p));
}

/// App. B.3.2, Fig. B.3-1: lateral spring F'_y(y_local), lb: K_Y to the gib clearance D_HG,
/// then K_2Y (the gib). Odd.
inline Eval lateral_spring(const Elements& e, double y_local) {
  return odd_two_rate(y_local, e.k_y, e.gib_clearance, e.k_2y);
}

/// App. B.3.2: lateral damper F''_y = B_Y y_local_dot, lb (linear equivalent of the
/// 4,000 lb friction per side, C.4 note 2).
inline Eval lateral_damper(const Elements& e, double y_local_dot) { return {e.b_y * y_local_dot, e.b_y}; }

/// App. B.3.3, Fig. B.3-2 (lost): one spring group, force increment about static, lb.
/// **Reading** (docs/components.md): K_Z/2 about static; solid after COMSG more compression, then K_2Z/2;
/// the total spring force never goes below zero, so past EXT_SG of extension (the static
/// deflection) the group is free and the increment stays at K_Z/2 EXT_SG (the static load).
inline Eval vertical_spring(const Elements& e, double z_local) {
  if (z_local >= e.static_deflection) return {e.k_z_side * e.static_deflection, 0.0};
  if (z_local > -e.travel_to_solid) return {e.k_z_side * z_local, e.k_z_side};
  return {-e.k_z_side * e.travel_to_solid + e.k_2z_side * (z_local + e.travel_to_solid), e.k_2z_side};
}

/// App. B.3.3, Fig. B.3-3 (lost): friction snubber of one side on z_local_dot, lb.
/// **Reading** (docs/components.md): slope B_Z/2 (10,000 lb s/in) saturating at FSNU in extension and
/// FSND in compression (4,000 lb, reached at 0.4 in/s).
inline Eval snubber(const Elements& e, double z_local_dot) {
  return saturated_linear(z_local_dot, e.snubber_slope_side, e.snubber_up, e.snubber_down);
}

/// App. B.3.4, Figs. B.3-4/5 (lost): body/bolster roll moment T_x(phi_R), lb in, per truck.
///   C-1 |phi| <= Phi_1:                   K_XXR phi (centreplate in full contact)
///   C-2 Phi_1 < |phi| <= Phi_1 + Phi_3:   MOM_1 = W_C R_CP / 2 (rocking on the plate's edge)
///   C-3 up to Phi_2 + Phi_3:              MOM_1 + K_XXR (|phi| - Phi_1 - Phi_3) (plate and
///                                         sidebearer bear)
///   C-4 beyond:                           MOM_2 = W_C L_SB / 2 (rocking on the sidebearer)
/// **Reading**: Phi_3 = CL_SB/(L_SB - R_CP) is counted from the end of C-1 (the rotation about
/// the plate's edge that closes the sidebearer clearance). Odd, continuous.
inline Eval roll_moment(const Elements& e, double phi_r) {
  const double a = std::fabs(phi_r);
  const double c3_start = e.phi_1 + e.phi_3;
  const double c3_end = c3_start + (e.mom_2 - e.mom_1) / e.k_roll;
  if (a < e.phi_1) return {e.k_roll * phi_r, e.k_roll};
  if (a < c3_start) return {std::copysign(e.mom_1, phi_r), 0.0};
  if (a < c3_end) return {std::copysign(e.mom_1 + e.k_roll * (a - c3_start), phi_r), e.k_roll};
  return {std::copysign(e.mom_2, phi_r), 0.0};
}

/// App. B.3.5, Fig. B.3-6 (lost): centreplate friction moment T_z(psi_local_dot), lb in.
/// **Reading** (docs/components.md): a linear ramp to T_CP over D_CP, then constant T_CP. Odd.
inline Eval centerplate_friction(const Elements& e, double psi_local_dot) {
  const double k = e.centerplate_moment / e.centerplate_rate;
  return saturated_linear(psi_local_dot, k, e.centerplate_moment, e.centerplate_moment);
}

/// App. B.3.6, Fig. B.3-7: tramming torque T_R(psi_rel), lb in: K_ZT to Psi_NT, then K_ZZNT
/// (clearances in gibs and bearings taken up). Odd.
inline Eval tramming_torque(const Elements& e, double psi_rel) {
  return odd_two_rate(psi_rel, e.k_tram, e.tram_clearance, e.k_tram_2);
}

}  // namespace simcar::suspension
