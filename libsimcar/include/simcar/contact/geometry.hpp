#pragma once
/// \file geometry.hpp
/// Contact geometry of a wheelset on two rails, precomputed into a table over the wheelset's
/// lateral shift (§6.2's "tabular representations for wheel/rail geometry").
///
/// Method (rigid profiles, the standard min-distance method; e.g. Wickens, Fundamentals of
/// Rail Vehicle Dynamics, 2003, ch. 3; Iwnicki (ed.), Handbook of Railway Vehicle Dynamics,
/// 2006, ch. 4): the two wheels are the same profile mirrored, on a rigid axle; the two rails
/// the same profile mirrored, each canted inward by `rail_cant` and placed so that their gauge
/// faces, at `gauge_depth_in` below the top of rail, are `gauge_in` apart. For a lateral shift
/// y of the wheelset (toward the LEFT rail, simcar's +y) the wheelset's roll and height follow
/// from the vertical constraint: both wheels touch their rails, i.e. the smallest vertical gap
/// between wheel and rail is zero on each side. The roll is found by regula falsi (Illinois)
/// on gap_left(roll) - gap_right(roll), the gap of each side being the minimum over the wheel
/// sampled every `search_step_in` and refined by a parabola through the three smallest.
/// The solver's variable is the wheelset's shift at rail level, yc = y + r0 sin(roll): at a
/// fixed axle shift y the gap is not monotone in the roll once a flange steeper than
/// atan(B/r0) is engaged (rolling about the axle swings the flange into the rail). The rows
/// are kept on the uniform yc grid out to where the wheel leaves the rail; rail_level_shift()
/// maps the axle's shift y (the dynamics' variable) to yc. That map is the inverse of
/// y = yc - r0 sin(roll) while y grows with yc; on a flange steeper than atan(2B/r0) (about
/// 73 deg) the climbing wheelset's axle would move back toward the track centre, and from
/// that turning point on simcar lets yc grow with y at slope 1 (a documented simplification:
/// the climb proceeds as the axle is pushed further).
/// The wheelset's yaw is not part of the table (simcar's simplification: no flange lead; the
/// yaw enters only the creepages, law.hpp).
///
/// Two-point contact: each wheel is split at `wheel_split_y` into a tread part (toward the
/// field) and a flange part (toward the flange); each part's minimum gap is a candidate contact
/// ("slot"). The slot whose gap is zero carries the rigid contact; the other one's gap says how
/// close it is (two-point contact where both are zero). The split is put in the middle of the
/// largest jump of the rigid contact point across the wheel as y grows, or, where the contact
/// moves without a jump (a conformal pair), where the wheel's slope reaches 0.6 rad (34 deg).
///
/// Every per-side quantity is given in that side's own frame: lateral positions positive toward
/// that side's field side, contact angles positive where the rail surface rises toward the
/// field side (the gauge-side slope: the normal force pushes the wheel toward the track centre).

#include <array>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "simcar/contact/hertz.hpp"
#include "simcar/contact/profile.hpp"

namespace simcar::contact {

/// The wheelset, the track and the numerics of the table. Units in, rad.
struct ContactSetup {
  double gauge_in = 56.5;         ///< between the gauge faces, measured gauge_depth_in below the top of rail
  double gauge_depth_in = 0.625;  ///< 5/8 in (North American practice)
  double rail_cant = 1.0 / 40.0;  ///< tangent of the inward rail cant (1:40); 0 for upright rails
  double back_to_back_in = 53.0;  ///< between the flange backs of the two wheels
  /// Lateral distance from a wheel's flange back (the inside face of its rim) to its tape line.
  double flange_back_to_tape_line_in = 2.75;
  double wheel_radius_in = 18.0;         ///< radius at the tape line
  double y_max_in = 1.0;                 ///< the table covers -y_max .. y_max
  double y_step_in = 0.005;              ///< between table rows
  double search_step_in = 0.002;         ///< wheel sampling of the min-distance search
  double two_point_tolerance_in = 4e-4;  ///< a second gap below this counts as two-point contact (CSV)
  Material material;
};

/// Throws InputError ("contact.<field>") for a setup field out of its range.
void validate(const ContactSetup& s);

/// One candidate contact of one wheel (a slot), in its side's own frame.
struct ContactPoint {
  double gap = 0;            ///< vertical gap at the rigid wheelset position, in (0 where it carries the contact)
  double angle = 0;          ///< contact angle to the track plane, rad (+: gauge-side slope)
  double radius = 0;         ///< wheel radius at the point, in
  double lateral = 0;        ///< lateral position from the track centreline, in (+ toward this side)
  double wheel_y = 0;        ///< position on the wheel profile, in (from the tape line)
  double rail_y = 0;         ///< position on the rail profile, in (from the head's centre line)
  double a_coef = 0;         ///< Hertz semi-axis along the track at 1 lb, in lb^(-1/3)
  double b_coef = 0;         ///< Hertz semi-axis across the track at 1 lb, in lb^(-1/3)
  double approach_coef = 0;  ///< Hertz approach at 1 lb, in lb^(-2/3)
  double c11 = 0, c22 = 0, c23 = 0;  ///< Kalker's coefficients at this ellipse shape
  /// (1 + (r - r0) droll/dyc) / cos(angle): the lateral creepage is factor * (dyc/dy) ydot/v
  /// - psi cos(angle).
  double lateral_creep_factor = 1;
  double sin_axle_angle = 0;  ///< sin(angle - roll of this side), for the spin creepage
};

enum Side : int { left = 0, right = 1 };
enum Slot : int { tread = 0, flange = 1 };

/// One row of the table: the rigid wheelset at lateral shift y (+ toward the left rail).
struct ContactRow {
  double y = 0;              ///< the table's variable: the shift at rail level, yc = axle_y + r0 sin(roll), in
  double rail_level_y = 0;   ///< = y
  double axle_y = 0;         ///< the axle centre's shift, in
  double roll = 0;           ///< wheelset roll, rad, + left side up
  double height = 0;         ///< axle centre height from its centred value, in (+ up)
  double droll_dy = 0;       ///< d roll / d yc, rad/in
  ContactPoint point[2][2];  ///< [Side][Slot]
};

/// The precomputed table: immutable after construction; lookups do not allocate.
class ContactTable {
 public:
  ContactTable(ContactSetup setup, std::vector<ContactRow> rows, double wheel_split_y, double flange_max_angle,
               std::string wheel_source, std::string rail_source);
  const ContactSetup& setup() const { return setup_; }
  const std::vector<ContactRow>& rows() const { return rows_; }
  double y_min() const { return rows_.front().y; }
  double y_max() const { return rows_.back().y; }
  /// The table's rail-level shift yc for an axle shift y (odd in y); `slope` gets dyc/dy.
  double rail_level_shift(double axle_y, double* slope = nullptr) const;
  /// Row interpolated linearly at the rail-level shift yc (clamped to the table's range).
  void lookup(double y, ContactRow& out) const;
  /// The same, with only the points of `side` (the row's own fields and point[side]; the other
  /// side's points are left as they were): half the interpolation, for a law that needs one side.
  void lookup(double y, Side side, ContactRow& out) const;
  /// Rates of change of a side's two slots in the cell that holds yc, per inch of yc: the
  /// slopes of the linear interpolation (0 past the table's ends, where the lookup holds the
  /// end row). For a law's Newton step on the rail's give (law.cpp).
  struct SlotSlopes {
    double gap[2] = {0, 0};
    double angle[2] = {0, 0};
  };
  /// lookup(y, side, out), and the slopes of that side's slots at y.
  void lookup(double y, Side side, ContactRow& out, SlotSlopes& slopes) const;
  ContactRow at(double y) const {
    ContactRow r;
    lookup(y, r);
    return r;
  }
  /// The wheel coordinate splitting tread from flange slots, in.
  double wheel_split_y() const { return wheel_split_y_; }
  /// Largest slope angle of the wheel's flange, rad (the delta of Nadal's formula).
  double flange_max_angle() const { return flange_max_angle_; }
  /// Smallest axle shift y >= 0 at which the left wheel's flange slot touches (gap 0), in;
  /// +infinity if it never does within the table. By symmetry the right flange at -this.
  double flange_contact_y() const { return flange_contact_y_; }
  /// Radius of both wheels' contacts at y = 0 (the centred rolling radius), in.
  double centred_rolling_radius() const;
  const std::string& wheel_source() const { return wheel_source_; }
  const std::string& rail_source() const { return rail_source_; }

 private:
  // the row fields and the points of sides first..last at yc = y (both lookups)
  void lookup_sides(double y, Side first, Side last, ContactRow& out, SlotSlopes* slopes = nullptr) const;
  ContactSetup setup_;
  std::vector<ContactRow> rows_;
  double wheel_split_y_;
  double flange_max_angle_;
  double flange_contact_y_;
  double turn_axle_y_ = 0, turn_offset_ = 0, map_step_ = 1;
  std::vector<double> map_;  // yc at axle shifts -na..na map_step_
  // axle shifts |y| in (sliver_from_, turn_axle_y_) map by the rows [begin, end] (the sliver
  // past the grid's last node); infinite: no sliver
  double sliver_from_ = std::numeric_limits<double>::infinity();
  std::size_t sliver_row_begin_ = 0, sliver_row_end_ = 0;
  std::string wheel_source_, rail_source_;
};

/// Builds the table. InputError if the setup is out of range, the rail profile does not reach
/// the gauge point, or no contact is found at some y (e.g. y_max beyond the flange).
ContactTable build_contact_table(const Profile& wheel, const Profile& rail, const ContactSetup& setup = {});

/// build_contact_table's table, shared: the same inputs (both profiles' points and sources, every
/// setup field) give the same table, built once and kept for the next caller (the last 16 tables
/// of the process; thread-safe). A study's runs and a limit search's probes on one profile pair
/// and gauge build it once, not once a run. The table is immutable, so sharing changes nothing
/// it computes.
std::shared_ptr<const ContactTable> shared_contact_table(const Profile& wheel, const Profile& rail,
                                                         const ContactSetup& setup = {});

/// The slot carrying the rigid contact (the smaller gap) of `side` in `row`.
inline const ContactPoint& primary(const ContactRow& row, Side side) {
  const ContactPoint* p = row.point[side];
  return p[flange].gap < p[tread].gap ? p[flange] : p[tread];
}

/// The table as CSV text, one row per table row. Columns: y_in, delta_r_in (rolling radius
/// left - right of the rigid contacts), contact_angle_left_rad, contact_angle_right_rad,
/// roll_rad, then height_in, for each side: wheel_y, rail_y, lateral position, radius, the
/// flange slot's gap and contact angle, two_point (0/1), and the Hertz semi-axes a, b at
/// 1 lb as a_coef/b_coef. Header on the first line.
std::string contact_table_csv(const ContactTable& table);

}  // namespace simcar::contact
