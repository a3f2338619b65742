#pragma once
/// \file wheelrail.hpp
/// Wheel/rail parameters of the approximate law of §3.3 (App. C.4 "Rail Wheel Parameters"),
/// and the named profile variants of §3.4 / docs/components.md.

#include <cmath>
#include <array>
#include <string>

#include "simcar/core/choices.hpp"
#include "simcar/core/error.hpp"
#include "simcar/core/units.hpp"

namespace simcar {

/// Which wheel/rail law the vehicle's dynamics use (scenario `wheel_rail.law`): the report's
/// approximate law of §3.3 (wheelrail/approximate.hpp; the default, reproducing the report), or
/// the profile-based law the report recommends in §6.2 (contact/law.hpp: contact-geometry
/// tables of two profile files and Kalker's creep law; docs/contact.md).
enum class WheelRailLaw { approximate, profile };
constexpr std::array<Choice<WheelRailLaw>, 2> choices(WheelRailLaw) {
  return {{{WheelRailLaw::approximate, "approximate"}, {WheelRailLaw::profile, "profile"}}};
}

struct WheelRailParams {
  double cone_angle = 0.05;                        ///< alpha, rad: tread cone semi-angle (effective conicity)
  double longitudinal_creep_coefficient = 1.96e6;  ///< F11, lb (at V_static)
  double lateral_creep_coefficient = 1.83e6;       ///< F22, lb (at V_static; scales as R^(2/3))
  double friction = 0.375;                         ///< mu, tread friction coefficient
  double flange_angle_deg = 67.0;                  ///< delta, deg: maximum flange angle
  double flange_lead_stiffness = 1.0e6;            ///< K_LEAD, lb/in: slope of the flange force (Fig. 3.3-1)
  /// CR at the reference gauge, in: lateral play of a centred wheelset to flange contact.
  double semi_clearance_at_reference_gauge = 0.325;
  double reference_gauge = 56.5;  ///< in: the gauge at which CR = semi_clearance_at_reference_gauge
  /// Rails that yield (§2.4.3, Fig. 2.4-6), in the dynamics: a lateral compliance of the flanged
  /// rail's head in series with the flange contact, delta = max(0, slope L - offset) (L in kips).
  /// 0 (the default): rigid rails, as SIMCAR ran; the report's restraint curve is 0.067 in/kip
  /// and 0.57 in, and the drop measures then count only what the dynamics have not already.
  double rail_restraint_slope_in_per_kip = 0.0;
  double rail_restraint_offset_in = 0.57;  ///< the offset of that line, in

  /// §3.3: new AAR 1:20 wheel on new 132 lb/yd AREA rail (the study's default).
  static WheelRailParams new_wheels() { return WheelRailParams{}; }
  /// §3.4.3 / docs/components.md: worn CNA wheel on side-worn rail, as measured at 57.5 in gauge.
  static WheelRailParams worn_wide_gauge() {
    WheelRailParams w;
    w.cone_angle = 0.071;
    return w;
  }
  /// §3.4.3 / docs/components.md: worn CNA wheel on side-worn rail at standard gauge (also the Starr
  /// comparison of chapter 4).
  static WheelRailParams worn_standard_gauge() {
    WheelRailParams w;
    w.cone_angle = 0.18;
    return w;
  }

  /// Semi-clearance CR of a wheelset in a track of `gauge_in`: CR grows by half of every inch
  /// of extra gauge (App. B.3.7, docs/components.md).
  double semi_clearance(double gauge_in) const {
    return semi_clearance_at_reference_gauge + 0.5 * (gauge_in - reference_gauge);
  }
  /// The gauge at which CR is 0: the wheelset has no lateral play there, and a track must be
  /// wider everywhere.
  double no_play_gauge() const { return reference_gauge - 2.0 * semi_clearance_at_reference_gauge; }
};

/// §3.3.1: F11 and F22 are given at the car's static wheel load V_static, and the creep force
/// scales as R^(2/3) of the load (Kalker's coefficients follow the Hertz contact area, which
/// grows as the load to the 2/3). The same wheel/rail pair under a car of another static wheel
/// load: F (v_static_to / v_static_from)^(2/3). Both loads must be > 0.
inline WheelRailParams creep_coefficients_at(WheelRailParams w, double v_static_from, double v_static_to) {
  require_positive("v_static_from", v_static_from, "lb");
  require_positive("v_static_to", v_static_to, "lb");
  const double r = std::cbrt(v_static_to / v_static_from);
  w.longitudinal_creep_coefficient *= r * r;
  w.lateral_creep_coefficient *= r * r;
  return w;
}

/// Calls `v(name, field, unit, lo, hi[, description])` for every wheel/rail parameter.
template <class Visitor>
void visit_fields(WheelRailParams& p, Visitor&& v) {
  const auto f = [&](const char* name, double& x, const char* unit, double lo, double hi, const char* doc) {
    detail::visit_call(v, name, x, unit, lo, hi, doc);
  };
  f("cone_angle", p.cone_angle, "rad", 0.0, 0.5, "alpha, rad: tread cone semi-angle (effective conicity)");
  f("longitudinal_creep_coefficient", p.longitudinal_creep_coefficient, "lb", 1.0, 1e9, "F11, lb (at V_static)");
  f("lateral_creep_coefficient", p.lateral_creep_coefficient, "lb", 1.0, 1e9, "F22, lb (at V_static; scales as R^(2/3))");
  f("mu", p.friction, "", 1e-3, 1.5, "mu, tread friction coefficient");
  f("flange_angle_deg", p.flange_angle_deg, "deg", 45.0, 85.0, "delta, deg: maximum flange angle");
  f("flange_lead_stiffness", p.flange_lead_stiffness, "lb/in", 1.0, 1e12, "K_LEAD, lb/in: slope of the flange force (Fig. 3.3-1)");
  f("semi_clearance_at_reference_gauge", p.semi_clearance_at_reference_gauge, "in", 0.0, 3.0, "CR at the reference gauge, in: lateral play of a centred wheelset to flange contact.");
  f("reference_gauge", p.reference_gauge, "in", 50.0, 70.0, "in: the gauge at which CR = semi_clearance_at_reference_gauge");
  f("rail_restraint_slope_in_per_kip", p.rail_restraint_slope_in_per_kip, "in/kip", 0.0, 1.0, "Rails that yield (§2.4.3, Fig. 2.4-6), in the dynamics: a lateral compliance of the flanged rail's head in series with the flange contact, delta = max(0, slope L - offset) (L in kips). 0 (the default): rigid rails, as SIMCAR ran; the report's restraint curve is 0.067 in/kip and 0.57 in, and the drop measures then count only what the dynamics have not already.");
  f("rail_restraint_offset_in", p.rail_restraint_offset_in, "in", 0.0, 5.0, "the offset of that line, in");
}

/// Throws InputError ("wheel_rail.<name>") for a field outside its bounds. The flange angle
/// must also keep mu tan(delta) < 1 wherever the negative-angle Nadal value is asked for; that
/// check lives with that function.
inline void validate(const WheelRailParams& p) { validate_fields("wheel_rail.", p); }

}  // namespace simcar
