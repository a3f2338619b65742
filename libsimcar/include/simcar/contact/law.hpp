#pragma once
/// \file law.hpp
/// The profile-based wheel/rail law: a drop-in for wheelrail::wheelset_forces (approximate.hpp)
/// built from a ContactTable and a creep law, so that gravitational stiffness, spin creep,
/// two-point contact, flange climb and gauge spreading come out of the profiles' geometry.
///
/// Same contract as the approximate law: WheelsetState in (y toward the LEFT rail, psi
/// nose-left, relative to the track), WheelsetForces out (forces each wheel exerts ON THE
/// RAIL, lateral + left). Per wheel and contact (tread and flange slot of the table):
///
/// - Normal loads. The vertical load V of the wheel is carried by its contacts. With two
///   candidates (two-point contact) the load is split elastically: both see the same vertical
///   approach D of the wheel, contact i the normal approach (D - gap_i) cos(angle_i), Hertz
///   N_i = ((D - gap_i) cos(angle_i) / approach_coef_i)^(3/2); D from
///   sum N_i (cos(angle_i) + s tau_i sin(angle_i)) = V (Newton), tau_i = T_i/N_i the contact's
///   tangential-to-normal ratio (0 in a first pass, the creep law's in the second). This is the
///   vertical equilibrium of Nadal's derivation (report §3.3.1) and lets flange climb emerge.
/// - Creepages in each contact's right-handed frame (x forward, lateral axis t, normal
///   n = x cross t, n toward the wheel), derived for a rigid wheelset rolling at
///   omega = 2 v / (r_left + r_right) (free rolling, no traction torque; r the load-weighted
///   radii): xi = 1 - omega r / v - Y psi_dot / v (Y the contact's lateral position),
///   eta = (1 + r droll/dy) ydot/(v cos angle) - psi cos angle, spin
///   phi = -s (omega/v) sin(angle - s roll) + (psi_dot/v) cos angle, s = +1 left, -1 right.
/// - Creep forces from Kalker's linear theory with Hertz's ellipse at N_i, saturated by the
///   cubic (creep.hpp, fast; default) or by FASTSIM.
/// - On the rail, lateral: s N sin(angle) - T cos(angle) (T the creep force on the wheel along
///   t); the axle yaw moment on the rails: sum Y_i F_x,i (F_x on the wheel).
///
/// Rail compliance: each flanged rail deflects outward by F_flange/K (rail_lateral_stiffness),
/// F_flange the flange slot's lateral force, found per side as the root of
/// h(q) = q - q0 + F_flange(q)/K (Newton and secant steps inside a bracket, to |h| < 1e-10 in;
/// law.cpp); the table is looked up at the deflected shift. Past the
/// table's end (the rigid climb limit) the lookup holds the last row: the flange force stops
/// growing, like the approximate law's cap. Where a rail gave way, omega is taken once more
/// from the contacts found (the rigid positions' radii are those of a wheel further up its
/// flange) and both sides solved again: one correction, not iterated, so the forces stay a
/// continuous function of the state.
///
/// Continuity: the axle shift y maps to the table's rail-level shift yc through the table's
/// map except on its last sliver before the turning point (y_turn, where the flange steeper
/// than atan(2B/r0) takes the contact), which the law bridges with the rows' exact inverse;
/// the law is then continuous in y and in the wheel loads through the two-point band and the
/// compliance ramp (tested). One step remains where h(q) is not monotone: once the tread has
/// unloaded (the wheel on its flange alone) F_flange falls as the wheel climbs, and where it
/// falls faster than K the equilibrium of the rail's spring and the flange snaps further up the
/// flange (a limit point, the onset of climb: about 1,000 lb at psi = -0.02 rad, y = 0.4155 in,
/// L/V 2.1 on AAR-1B/136RE; docs/contact.md, limits).
///
/// Gauge: the table is built at one gauge; the state's semi_clearance relative to
/// `nominal_semi_clearance_in` moves each rail outward by the difference d (half the gauge
/// widening) by looking each side up at its own shift (y - d for the left, y + d for the
/// right). overlap_left = y - d - y_f, overlap_right = -y - d - y_f with y_f the table's
/// flange_contact_y (the shift at which the flange slot first takes the contact).

#include <cstddef>
#include <limits>
#include <memory>

#include "simcar/contact/creep.hpp"
#include "simcar/contact/geometry.hpp"
#include "simcar/wheelrail/approximate.hpp"

namespace simcar::contact {

enum class Saturation { cubic, fastsim };

/// Parameters of the profile law. Units in, lb, rad.
struct ProfileLawParams {
  double friction = 0.375;    ///< mu (the report's tread value)
  double creep_factor = 1.0;  ///< multiplies Kalker's coefficients (e.g. 0.5 for contaminated rail)
  Saturation saturation = Saturation::cubic;
  int fastsim_nx = 10;  ///< FASTSIM elements per strip (Saturation::fastsim only)
  int fastsim_ny = 10;  ///< FASTSIM strips
  /// The semi_clearance the vehicle passes at the table's gauge (no gauge change). Required:
  /// with simcar's vehicle it is WheelRailParams::semi_clearance(gauge of the table).
  double nominal_semi_clearance_in = std::numeric_limits<double>::quiet_NaN();
  /// Lateral stiffness of the flanged rail, lb/in: the rail gives way under the flange
  /// slot's lateral force (only that one), so the flange force ramps up over F/K instead of
  /// over the rigid profiles' few thousandths of an inch. The report's K_LEAD (§3.3.1,
  /// App. C.4) by default; 0 for rigid rails.
  double rail_lateral_stiffness = 1.0e6;
  /// Floor of cos(angle) + s tau sin(angle) in the vertical equilibrium: below it (mu tan(angle)
  /// near 1 with the wheel sliding up the flange, the wheelset "locks" as in §3.3.3) the normal
  /// force is held at V / floor.
  double equilibrium_floor = 0.02;
};

/// Throws InputError ("profile_law.<field>") for a parameter out of its range.
void validate(const ProfileLawParams& p);

/// The law: a shared immutable table and its parameters. Copyable, cheap.
struct ProfileLaw {
  std::shared_ptr<const ContactTable> table;
  ProfileLawParams params;
  double shear_modulus = 0;  ///< G of the table's material, lb/in^2
};

/// Validates the parameters and wraps the table (InputError if it is null).
ProfileLaw make_profile_law(std::shared_ptr<const ContactTable> table, const ProfileLawParams& params);

/// Forces and moment of both wheels on the rails; the contract of wheelrail::wheelset_forces.
/// No allocation. `flange_left/right` are the lateral forces of the flange slots on the rail
/// (outward, >= 0); `flanging` is +1/-1 where a flange slot carries load (the larger if both).
/// `creepage` reports the right wheel's load-weighted longitudinal creepage and ydot/v - psi.
wheelrail::WheelsetForces wheelset_forces(const ProfileLaw& law, const wheelrail::WheelsetState& w);

/// Per-contact detail of one evaluation (for tests and diagnostics): normal force, creepages
/// and tangential forces on the wheel in the contact frame, [Side][Slot].
struct ContactDetail {
  double normal[2][2] = {};
  double xi[2][2] = {}, eta[2][2] = {}, spin[2][2] = {};
  double fx[2][2] = {}, ft[2][2] = {};  ///< creep force on the wheel: longitudinal, along t
  ContactRow row_left,
      row_right;  ///< the table rows used for each side (point[left] of row_left, point[right] of row_right)
};
wheelrail::WheelsetForces wheelset_forces(const ProfileLaw& law, const wheelrail::WheelsetState& w,
                                          ContactDetail* detail);

}  // namespace simcar::contact
