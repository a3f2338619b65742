#pragma once
/// \file vehicle.hpp
/// Vehicle parameters (App. C.4): the loaded 100-ton hopper as the default, and the values
/// derived from them (W_C, MOM_1, MOM_2, Phi_1..3, V_static).
///
/// Units: in, lbf, s, rad. Masses in lb s^2/in, inertias in lb in s^2. Values are per truck
/// where the report gives them per truck (stiffnesses and damping), per side where said.
/// The two trucks are identical (App. C.4 lists truck A only).

#include <string>

#include "simcar/core/error.hpp"
#include "simcar/core/units.hpp"

namespace simcar {

struct VehicleParams {
  // --- masses and inertias (App. C.4) ---
  double body_mass = 630.77;                        ///< M_C, lb s^2/in (body with lading)
  double body_twist_modal_inertia = 912000.0;       ///< M_XC, lb in s^2 (= 0.5 I_XC, C.4 note 1)
  double body_vertical_bending_modal_mass = 317.2;  ///< M_YC, lb s^2/in (= 0.509 M_C)
  double body_lateral_bending_modal_mass = 317.2;   ///< M_ZC, lb s^2/in (= 0.509 M_C)
  double bolster_mass = 3.78;                       ///< M_B, lb s^2/in, per truck
  double sideframe_mass = 2.983;                    ///< M_S, lb s^2/in, each of two per truck
  double wheelset_mass = 7.731;                     ///< M_W, lb s^2/in, each of two per truck
  double body_roll_inertia = 1824000.0;             ///< I_XC, lb in s^2
  double body_pitch_inertia = 16800000.0;           ///< I_YC, lb in s^2
  double body_yaw_inertia = 16657000.0;             ///< I_ZC, lb in s^2
  double bolster_roll_inertia = 2757.0;             ///< I_BX, lb in s^2
  double bolster_yaw_inertia = 2757.0;              ///< I_BZ, lb in s^2
  double sideframe_yaw_inertia = 1366.0;            ///< I_S, lb in s^2, each sideframe
  double wheelset_yaw_inertia = 5889.0;             ///< I_W, lb in s^2, each wheelset

  // --- stiffnesses per truck ---
  double lateral_stiffness = 20400.0;                   ///< K_Y, lb/in, within the gib clearance
  double lateral_stiffness_on_gib = 1020000.0;          ///< K_2Y, lb/in, after the gib clearance
  double vertical_stiffness = 44200.0;                  ///< K_Z, lb/in per truck (K_Z/2 per side)
  double vertical_stiffness_solid = 2406000.0;          ///< K_2Z, lb/in per truck, springs solid
  double roll_contact_stiffness = 1.0e9;                ///< K_XXR, lb in/rad, body/bolster contact
  double tram_stiffness = 34300000.0;                   ///< K_ZT, lb in/rad
  double tram_stiffness_after_clearance = 343000000.0;  ///< K_ZZNT, lb in/rad (= 10 K_ZT)

  // --- damping and friction per truck ---
  double lateral_damping = 3242.0;               ///< B_Y, lb s/in (C.4 note 2)
  double snubber_slope = 20000.0;                ///< B_Z, lb s/in per truck (B_Z/2 per side)
  double snubber_friction_up = 4000.0;           ///< FSNU, lb each side (extension)
  double snubber_friction_down = 4000.0;         ///< FSND, lb each side (compression)
  double centerplate_friction_moment = 56190.0;  ///< T_CP, lb in
  double centerplate_free_rate = 1.745e-3;       ///< D_CP (Delta_CP), rad/s

  // --- dimensions ---
  double truck_semi_spacing = 243.0;          ///< L_T, in (truck centers 2 L_T apart)
  double cg_height_above_centerplate = 60.0;  ///< H_T, in
  double half_wheelbase = 35.0;               ///< A, in
  double half_contact_distance = 29.75;       ///< B, in, lateral half distance of contacts
  double spring_group_semi_spacing = 39.52;   ///< W_SG, in
  double bolster_height = 21.7;               ///< H_SG, in, truck roll lever of the bolster
  double gib_clearance = 0.375;               ///< D_HG (Delta_hg), in
  double wheel_radius = 18.0;                 ///< R_0, in, mean rolling radius
  double sidebearer_semi_spacing = 25.0;      ///< L_SB, in
  double sidebearer_clearance = 0.25;         ///< CL_SB, in
  double centerplate_radius = 7.0;            ///< R_CP, in
  double spring_travel_to_solid = 0.91;       ///< COMSG, in, compression from static
  double spring_static_deflection = 2.78;     ///< EXT_SG, in, extension to free length

  // --- body flexibility (App. C.4 note 1) ---
  double twist_frequency = 44.08;                   ///< Omega_x, rad/s
  double vertical_bending_frequency = 108.45;       ///< Omega_y, rad/s
  double lateral_bending_frequency = 63.90;         ///< Omega_z, rad/s
  double twist_mode_at_truck = 0.9274;              ///< Gamma_x
  double vertical_bending_mode_at_truck = 0.6237;   ///< Gamma_y
  double lateral_bending_mode_at_truck = 0.6237;    ///< Gamma_z
  double lateral_bending_slope_at_truck = 0.01028;  ///< Gamma'_z, 1/in

  // --- other nonlinear parameters ---
  double tram_clearance_angle = 0.05236;  ///< Psi_NT, rad

  double gravity = units::standard_gravity_in_s2;  ///< g, in/s^2

  /// Axle 1 to axle 4, in: 2 (L_T + A) (App. B.1's geometry).
  double axle_spread() const { return 2.0 * (truck_semi_spacing + half_wheelbase); }
};

/// Calls `v(name, field, unit, lo, hi[, description])` for every parameter, in declaration order. The single
/// list that JSON input/output, validation and documentation all use (STYLE: one visit
/// function per config struct). `lo`/`hi` bound what the model accepts.
template <class Visitor>
void visit_fields(VehicleParams& p, Visitor&& v) {
  const auto f = [&](const char* name, double& x, const char* unit, double lo, double hi, const char* doc) {
    detail::visit_call(v, name, x, unit, lo, hi, doc);
  };
  constexpr double big = 1e12;
  f("body_mass", p.body_mass, "lb s^2/in", 1e-3, big, "M_C, lb s^2/in (body with lading)");
  f("body_twist_modal_inertia", p.body_twist_modal_inertia, "lb in s^2", 1e-3, big, "M_XC, lb in s^2 (= 0.5 I_XC, C.4 note 1)");
  f("body_vertical_bending_modal_mass", p.body_vertical_bending_modal_mass, "lb s^2/in", 1e-3, big, "M_YC, lb s^2/in (= 0.509 M_C)");
  f("body_lateral_bending_modal_mass", p.body_lateral_bending_modal_mass, "lb s^2/in", 1e-3, big, "M_ZC, lb s^2/in (= 0.509 M_C)");
  f("bolster_mass", p.bolster_mass, "lb s^2/in", 1e-3, big, "M_B, lb s^2/in, per truck");
  f("sideframe_mass", p.sideframe_mass, "lb s^2/in", 1e-3, big, "M_S, lb s^2/in, each of two per truck");
  f("wheelset_mass", p.wheelset_mass, "lb s^2/in", 1e-3, big, "M_W, lb s^2/in, each of two per truck");
  f("body_roll_inertia", p.body_roll_inertia, "lb in s^2", 1e-3, big, "I_XC, lb in s^2");
  f("body_pitch_inertia", p.body_pitch_inertia, "lb in s^2", 1e-3, big, "I_YC, lb in s^2");
  f("body_yaw_inertia", p.body_yaw_inertia, "lb in s^2", 1e-3, big, "I_ZC, lb in s^2");
  f("bolster_roll_inertia", p.bolster_roll_inertia, "lb in s^2", 1e-3, big, "I_BX, lb in s^2");
  f("bolster_yaw_inertia", p.bolster_yaw_inertia, "lb in s^2", 1e-3, big, "I_BZ, lb in s^2");
  f("sideframe_yaw_inertia", p.sideframe_yaw_inertia, "lb in s^2", 1e-3, big, "I_S, lb in s^2, each sideframe");
  f("wheelset_yaw_inertia", p.wheelset_yaw_inertia, "lb in s^2", 1e-3, big, "I_W, lb in s^2, each wheelset");
  f("lateral_stiffness", p.lateral_stiffness, "lb/in", 1e-3, big, "K_Y, lb/in, within the gib clearance");
  f("lateral_stiffness_on_gib", p.lateral_stiffness_on_gib, "lb/in", 1e-3, big, "K_2Y, lb/in, after the gib clearance");
  f("vertical_stiffness", p.vertical_stiffness, "lb/in", 1e-3, big, "K_Z, lb/in per truck (K_Z/2 per side)");
  f("vertical_stiffness_solid", p.vertical_stiffness_solid, "lb/in", 1e-3, big, "K_2Z, lb/in per truck, springs solid");
  f("roll_contact_stiffness", p.roll_contact_stiffness, "lb in/rad", 1e-3, big, "K_XXR, lb in/rad, body/bolster contact");
  f("tram_stiffness", p.tram_stiffness, "lb in/rad", 1e-3, big, "K_ZT, lb in/rad");
  f("tram_stiffness_after_clearance", p.tram_stiffness_after_clearance, "lb in/rad", 1e-3, big, "K_ZZNT, lb in/rad (= 10 K_ZT)");
  f("lateral_damping", p.lateral_damping, "lb s/in", 0.0, big, "B_Y, lb s/in (C.4 note 2)");
  f("snubber_slope", p.snubber_slope, "lb s/in", 1e-3, big, "B_Z, lb s/in per truck (B_Z/2 per side)");
  f("snubber_friction_up", p.snubber_friction_up, "lb", 0.0, big, "FSNU, lb each side (extension)");
  f("snubber_friction_down", p.snubber_friction_down, "lb", 0.0, big, "FSND, lb each side (compression)");
  f("centerplate_friction_moment", p.centerplate_friction_moment, "lb in", 0.0, big, "T_CP, lb in");
  f("centerplate_free_rate", p.centerplate_free_rate, "rad/s", 1e-9, 10.0, "D_CP (Delta_CP), rad/s");
  f("truck_semi_spacing", p.truck_semi_spacing, "in", 1.0, 2000.0, "L_T, in (truck centers 2 L_T apart)");
  f("cg_height_above_centerplate", p.cg_height_above_centerplate, "in", 0.0, 300.0, "H_T, in");
  f("half_wheelbase", p.half_wheelbase, "in", 1.0, 200.0, "A, in");
  f("half_contact_distance", p.half_contact_distance, "in", 10.0, 60.0, "B, in, lateral half distance of contacts");
  f("spring_group_semi_spacing", p.spring_group_semi_spacing, "in", 1.0, 100.0, "W_SG, in");
  f("bolster_height", p.bolster_height, "in", 0.0, 100.0, "H_SG, in, truck roll lever of the bolster");
  f("gib_clearance", p.gib_clearance, "in", 0.0, 10.0, "D_HG (Delta_hg), in");
  f("wheel_radius", p.wheel_radius, "in", 5.0, 40.0, "R_0, in, mean rolling radius");
  f("sidebearer_semi_spacing", p.sidebearer_semi_spacing, "in", 1.0, 100.0, "L_SB, in");
  f("sidebearer_clearance", p.sidebearer_clearance, "in", 0.0, 10.0, "CL_SB, in");
  f("centerplate_radius", p.centerplate_radius, "in", 0.1, 50.0, "R_CP, in");
  f("spring_travel_to_solid", p.spring_travel_to_solid, "in", 0.0, 20.0, "COMSG, in, compression from static");
  f("spring_static_deflection", p.spring_static_deflection, "in", 1e-3, 20.0, "EXT_SG, in, extension to free length");
  f("twist_frequency", p.twist_frequency, "rad/s", 1e-3, 1e4, "Omega_x, rad/s");
  f("vertical_bending_frequency", p.vertical_bending_frequency, "rad/s", 1e-3, 1e4, "Omega_y, rad/s");
  f("lateral_bending_frequency", p.lateral_bending_frequency, "rad/s", 1e-3, 1e4, "Omega_z, rad/s");
  f("twist_mode_at_truck", p.twist_mode_at_truck, "", -10.0, 10.0, "Gamma_x");
  f("vertical_bending_mode_at_truck", p.vertical_bending_mode_at_truck, "", -10.0, 10.0, "Gamma_y");
  f("lateral_bending_mode_at_truck", p.lateral_bending_mode_at_truck, "", -10.0, 10.0, "Gamma_z");
  f("lateral_bending_slope_at_truck", p.lateral_bending_slope_at_truck, "1/in", -1.0, 1.0, "Gamma'_z, 1/in");
  f("tram_clearance_angle", p.tram_clearance_angle, "rad", 0.0, 1.0, "Psi_NT, rad");
  f("gravity", p.gravity, "in/s^2", 1.0, 1000.0, "g, in/s^2");
}

/// Checks every field against the bounds of visit_fields and the relations the elements need
/// (sidebearer outside the centerplate). Throws InputError naming the field ("vehicle.<name>").
inline void validate(const VehicleParams& p) {
  validate_fields("vehicle.", p);
  if (!(p.sidebearer_semi_spacing > p.centerplate_radius))
    throw InputError("vehicle.sidebearer_semi_spacing", "value " + detail::format_number(p.sidebearer_semi_spacing) +
                                                            " in must exceed centerplate_radius (" +
                                                            detail::format_number(p.centerplate_radius) + " in)");
}

/// Values the report derives from the parameters (App. B.3.4, C.4, §3.3). Computed, not typed.
struct DerivedVehicle {
  double body_weight;                  ///< W_C = M_C g, lb
  double truck_weight;                 ///< (M_B + 2 M_S + 2 M_W) g, lb, one truck
  double static_wheel_load;            ///< V_static = (W_C + 2 truck weight) / 8, lb
  double roll_moment_centerplate;      ///< MOM_1 = W_C R_CP / 2, lb in, per truck (C-2)
  double roll_moment_sidebearer;       ///< MOM_2 = W_C L_SB / 2, lb in, per truck (C-4)
  double roll_angle_centerplate;       ///< Phi_1 = MOM_1 / K_XXR, rad
  double roll_angle_sidebearer;        ///< Phi_2 = MOM_2 / K_XXR, rad
  double roll_angle_clearance;         ///< Phi_3 = CL_SB / (L_SB - R_CP), rad (App. B.3.4, C-3)
  double spring_static_load_per_side;  ///< K_Z/2 * EXT_SG, lb (spring groups free at this extension)
};

/// App. C.4, B.3.4: the derived values. V_static counts body, bolsters, sideframes and
/// wheelsets; the report gives 32,868 lb (§3.4.3) without stating g.
inline DerivedVehicle derive(const VehicleParams& p) {
  DerivedVehicle d{};
  d.body_weight = p.body_mass * p.gravity;
  d.truck_weight = (p.bolster_mass + 2.0 * p.sideframe_mass + 2.0 * p.wheelset_mass) * p.gravity;
  d.static_wheel_load = (d.body_weight + 2.0 * d.truck_weight) / 8.0;
  d.roll_moment_centerplate = 0.5 * d.body_weight * p.centerplate_radius;
  d.roll_moment_sidebearer = 0.5 * d.body_weight * p.sidebearer_semi_spacing;
  d.roll_angle_centerplate = d.roll_moment_centerplate / p.roll_contact_stiffness;
  d.roll_angle_sidebearer = d.roll_moment_sidebearer / p.roll_contact_stiffness;
  d.roll_angle_clearance = p.sidebearer_clearance / (p.sidebearer_semi_spacing - p.centerplate_radius);
  d.spring_static_load_per_side = 0.5 * p.vertical_stiffness * p.spring_static_deflection;
  return d;
}

}  // namespace simcar
