#pragma once
/// \file scenario.hpp
/// A scenario: the car, the wheel/rail pair, the track and how to integrate, as one JSON
/// document (docs/scenario.md, docs/scenario.schema.json). Every field has a default (the
/// report's sample run of Figs. 5.2-1 to 5.2-11); a file gives only what differs.
/// Loading is strict: unknown keys, wrong types and out-of-range values are errors naming the
/// file, the dotted path, the value and what is allowed.

#include <optional>
#include <string>
#include <vector>

#include "simcar/integrate/simulate.hpp"
#include "simcar/params/vehicle.hpp"
#include "simcar/params/wheelrail.hpp"
#include "simcar/track/geometry.hpp"

namespace simcar {

/// The track of a scenario, in the units of the report's tables (deg, in, ft).
struct TrackScenario {
  double curve_deg = 5.0;                          ///< D, 0 = tangent
  std::string curve_direction = "right";           ///< "right" or "left"
  std::optional<double> balance_speed_mph = 15.0;  ///< elevation for balance at this speed ...
  std::optional<double> superelevation_in;         ///< ... unless given directly (wins when set)
  double elevation_base_in = 58.0;                 ///< 2B of eps (Table 5.2-1 calibration)
  double gauge_min_in = 56.5;                      ///< gauge between joints
  double gauge_max_in = 58.0;                      ///< gauge at the outer rail's cusped joints
  double crosslevel_cusp_in = 0.0;                 ///< depth of staggered low joints, both rails
  double sine_wavelength_ft = 39.0;                ///< sinusoidal alignment wavelength
  double sine_double_amplitude_in = 0.0;           ///< its peak-to-peak amplitude (0 = none)
  double rail_length_ft = 39.0;
  std::string joints = "staggered";        ///< "staggered" or "symmetric"
  double lateral_joint_length_in = 114.0;  ///< x_J of the cusps (calibrated, track/geometry.hpp)
  /// x_J of the vertical low joints, in; unset (null): the same as the cusps'. App. B.3.7 gives
  /// one exponential shape "in both vertical and horizontal perturbations", so one length.
  std::optional<double> vertical_joint_length_in;
  int lead_in_rail_lengths = 2;            ///< steady curve before the perturbations (§5.2.1)
  int perturbed_rail_lengths = 10;         ///< perturbed track after the lead-in
  /// An explicit layout instead of lead-in + perturbed; lengths in ft, amplitudes in in.
  std::vector<track::Segment> segments;
  /// The curve's layout (spirals: curvature and cant ramp linearly, docs/track.md): where the
  /// entry spiral starts (null: the curve extends back without end), the spirals' lengths, and
  /// the full curve's length between them (null: no exit).
  std::optional<double> curve_start_ft;
  double spiral_in_ft = 0.0;
  std::optional<double> curve_length_ft;
  double spiral_out_ft = 0.0;
  /// A measured (or constructed) geometry file, relative to the scenario file (docs/track.md):
  /// its design curvature and cant and its irregularities replace the analytic layout, which
  /// the scenario may then not give. Empty: none.
  std::string geometry_file;
  /// Random irregularities from the FRA track-class spectra (track/random.hpp), added to the
  /// joints from the start of the track. Unset (null): none.
  std::optional<track::RandomSpec> random;
};

/// Named readings of the report where its text allows more than one (docs/reproduction.md).
struct Readings {
  /// "cg": I_XC is the body's roll inertia about its centre of gravity, the axis of the roll
  /// equation of App. B.2 (physically consistent; the library default). "centerplate": the
  /// reading of the App. C.3 listing, whose body-roll row of F is scaled by HXCINV (not the
  /// IXCINV = 1/I_XC of C.2.2 that its D and G rows use), read as 1/(I_XC + M_C H_T^2): the
  /// inertia about the centre plate; the report study uses it to reproduce the report.
  std::string body_roll_inertia = "cg";
};

struct Scenario {
  std::string name = "sample";
  std::string description =
      "Figs. 5.2-1 to 5.2-11: 5 deg curve, 1.5 in outward cusps on the high rail, "
      "gauge 56.5-58.0 in, 15 mph, balanced, mu 0.5, new wheels";
  double speed_mph = 15.0;
  VehicleParams vehicle;
  std::string wheel_rail_profile = "new";  ///< "new", "worn_wide_gauge", "worn_standard_gauge"
  WheelRailParams wheel_rail = [] {
    WheelRailParams w;
    w.friction = 0.5;
    return w;
  }();
  std::optional<double> cone_angle;  ///< overrides the profile's alpha when set
  TrackScenario track;
  Readings readings;
  std::string integrator = "reduced-newton";
  /// s: the reduced integrators' fixed step, the observation interval of `full`
  /// (tests/test_report_verdicts.cpp); 0: reduced-newton's adaptive step from `tolerance`
  /// (integrate/simulate.hpp)
  double dt_s = 0.0005;
  double tolerance = 1e-3;  ///< reduced-newton's adaptive step (dt_s = 0): the local error tolerance
  double full_relative_tolerance = 1e-7;  ///< `full` only: the adaptive step's tolerances
  double full_absolute_tolerance = 1e-9;
  /// extra run after axle 1 leaves the layout, ft (default: the car's length, so that all
  /// four axles cross the whole track)
  std::optional<double> run_out_ft;
};

/// Loads a scenario: the defaults, overlaid with the file's fields (path empty: defaults
/// only), then each "dotted.path=value" of `sets` (value parsed as JSON, else as a string).
/// Throws InputError naming the source, the path, the value and what is allowed.
Scenario load_scenario(const std::string& path, const std::vector<std::string>& sets);

/// Parses a scenario from JSON text (`source` names it in errors), then applies `sets`.
Scenario parse_scenario(const std::string& json_text, const std::string& source, const std::vector<std::string>& sets);

/// The scenario as run, as JSON (every field).
std::string to_json_string(const Scenario& s, int indent = 2);

/// What a scenario becomes: the wheel/rail parameters (profile + overrides) and the track.
WheelRailParams resolved_wheel_rail(const Scenario& s);
track::TrackSpec track_spec(const Scenario& s, const VehicleParams& vp);

}  // namespace simcar
