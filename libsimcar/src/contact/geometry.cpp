// Contact geometry tables (contact/geometry.hpp).
#include "simcar/contact/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <deque>
#include <limits>
#include <mutex>
#include <sstream>
#include <utility>

#include "simcar/core/error.hpp"
#include "simcar/core/units.hpp"

namespace simcar::contact {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string num(double v) { return detail::format_number(v); }

// A rail's running surface in its side's own frame (u lateral from the track centreline,
// + toward the field side; Z up, 0 at the top of rail), after cant and gauge placement.
struct RailSurface {
  double u0 = 0, du = 0;
  std::vector<double> z;       // on the uniform u grid
  std::vector<double> fine_u;  // u of the fine rail-profile samples (strictly increasing)
  std::vector<double> fine_y;  // their rail-profile y
  double u_end() const { return u0 + du * static_cast<double>(z.size() - 1); }
  double height(double u) const {  // +infinity outside (no rail there)
    const double t = (u - u0) / du;
    if (!(t >= 0.0) || t > static_cast<double>(z.size() - 1)) return -kInf;
    std::size_t i = static_cast<std::size_t>(t);
    if (i >= z.size() - 1) i = z.size() - 2;
    const double w = t - static_cast<double>(i);
    return (1.0 - w) * z[i] + w * z[i + 1];
  }
  double rail_y(double u) const {
    const auto it = std::upper_bound(fine_u.begin(), fine_u.end(), u);
    if (it == fine_u.begin()) return fine_y.front();
    if (it == fine_u.end()) return fine_y.back();
    const std::size_t k = static_cast<std::size_t>(it - fine_u.begin());
    const double w = (u - fine_u[k - 1]) / (fine_u[k] - fine_u[k - 1]);
    return fine_y[k - 1] + w * (fine_y[k] - fine_y[k - 1]);
  }
};

RailSurface make_rail_surface(const Profile& rail, const ContactSetup& s) {
  const double cant = std::atan(s.rail_cant);
  const double c = std::cos(cant), sn = std::sin(cant);
  const double step = 0.0005;
  const auto n = static_cast<std::size_t>(std::ceil((rail.y_max() - rail.y_min()) / step)) + 1;
  const double h = (rail.y_max() - rail.y_min()) / static_cast<double>(n - 1);
  std::vector<double> yr(n), uu(n), zz(n);
  for (std::size_t k = 0; k < n; ++k) {
    yr[k] = rail.y_min() + h * static_cast<double>(k);
    const double zr = rail.z(yr[k]);
    // inward cant: the head turns about its axis so that its top leans toward the track
    // centre (-u): (y, z) -> (y cos - z sin, y sin + z cos)
    uu[k] = yr[k] * c - zr * sn;
    zz[k] = yr[k] * sn + zr * c;
  }
  const std::size_t crown = static_cast<std::size_t>(std::max_element(zz.begin(), zz.end()) - zz.begin());
  std::size_t lo = crown, hi = crown;
  while (lo > 0 && uu[lo - 1] < uu[lo]) --lo;
  while (hi + 1 < n && uu[hi + 1] > uu[hi]) ++hi;
  const double top = zz[crown];
  // the gauge point: on the gauge side (-u of the crown), gauge_depth_in below the top
  double ug = kInf;
  for (std::size_t k = crown; k > lo; --k) {
    if (zz[k - 1] <= top - s.gauge_depth_in) {
      const double w = (top - s.gauge_depth_in - zz[k]) / (zz[k - 1] - zz[k]);
      ug = uu[k] + w * (uu[k - 1] - uu[k]);
      break;
    }
  }
  if (!std::isfinite(ug))
    throw InputError(rail.source(), "the rail profile does not reach " + num(s.gauge_depth_in) +
                                        " in below the top of rail on its gauge side (y < 0, after the cant), so "
                                        "the gauge point cannot be placed; extend the gauge face");
  const double offset = 0.5 * s.gauge_in - ug;
  RailSurface r;
  for (std::size_t k = lo; k <= hi; ++k) {
    r.fine_u.push_back(offset + uu[k]);
    r.fine_y.push_back(yr[k]);
  }
  r.u0 = r.fine_u.front();
  r.du = step;
  const auto m = static_cast<std::size_t>(std::floor((r.fine_u.back() - r.u0) / step)) + 1;
  r.z.resize(m);
  std::size_t k = lo;
  for (std::size_t i = 0; i < m; ++i) {
    const double u = r.u0 + step * static_cast<double>(i) - offset;
    while (k + 1 < hi && uu[k + 1] < u) ++k;
    const double w = std::clamp((u - uu[k]) / (uu[k + 1] - uu[k]), 0.0, 1.0);
    r.z[i] = zz[k] + w * (zz[k + 1] - zz[k]) - top;
  }
  return r;
}

struct WheelSample {
  double y;   // on the wheel profile
  double uw;  // lateral distance from the wheelset centre, in the wheelset frame
  double rz;  // radius
};

struct MinGap {
  double gap = kInf;
  double wheel_y = 0;
};

struct Geometry {
  const Profile& wheel;
  const Profile& rail;
  ContactSetup s;
  RailSurface surface;
  std::vector<WheelSample> samples;
  double cant;

  Geometry(const Profile& w, const Profile& r, const ContactSetup& setup)
      : wheel(w), rail(r), s(setup), surface(make_rail_surface(r, setup)), cant(std::atan(setup.rail_cant)) {
    const double half_tape = 0.5 * s.back_to_back_in + s.flange_back_to_tape_line_in;
    const auto n = static_cast<std::size_t>(std::ceil((w.y_max() - w.y_min()) / s.search_step_in)) + 1;
    const double h = (w.y_max() - w.y_min()) / static_cast<double>(n - 1);
    samples.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double y = w.y_min() + h * static_cast<double>(i);
      samples[i] = {y, half_tape + y, s.wheel_radius_in + w.z(y)};
    }
  }

  // Smallest vertical gap wheel - rail over samples [from, to) of one side, at that side's
  // local shift q and roll phi, axle at height 0; refined by a parabola through the three
  // smallest samples where the minimum is inside the range. q is the shift of the wheelset
  // at the level of the tape-line circle's bottom (the axle's shift plus r0 sin(roll)), so
  // that rolling about that point lifts a wheel without swinging its flange into the rail.
  MinGap min_gap(double q, double phi, std::size_t from, std::size_t to) const {
    const double c = std::cos(phi), sn = std::sin(phi);
    const double r0 = s.wheel_radius_in;
    double best = kInf, before = kInf, after = kInf;
    std::size_t ib = to;
    double prev = kInf;
    for (std::size_t i = from; i < to; ++i) {
      const WheelSample& w = samples[i];
      const double u = q + w.uw * c + (w.rz - r0) * sn;
      const double zw = w.uw * sn - w.rz * c;
      const double zr = surface.height(u);
      const double g = std::isfinite(zr) ? zw - zr : kInf;
      if (g < best) {
        best = g;
        ib = i;
        before = prev;
        after = kInf;
      } else if (i == ib + 1) {
        after = g;
      }
      prev = g;
    }
    MinGap out;
    if (ib == to) return out;
    out.gap = best;
    out.wheel_y = samples[ib].y;
    if (std::isfinite(before) && std::isfinite(after)) {
      const double den = before - 2.0 * best + after;
      if (den > 0.0) {
        const double t = std::clamp(0.5 * (before - after) / den, -0.5, 0.5);
        out.gap = best - 0.25 * (before - after) * t;
        out.wheel_y = samples[ib].y + t * (samples[ib + 1].y - samples[ib].y);
      }
    }
    return out;
  }
  MinGap min_gap(double q, double phi) const { return min_gap(q, phi, 0, samples.size()); }

  // The wheelset's roll at rail-level shift y (+ toward the left rail) from the vertical
  // constraint, on the branch through `guess` (the neighbouring row's roll): the bracket grows
  // symmetrically about the guess until the gap difference changes sign, then regula falsi
  // (Illinois). False if no root lies within 0.05 rad of the guess (the wheel is off the rail).
  bool solve_roll(double y, double guess, double& out) const {
    auto f = [&](double phi) { return min_gap(y, phi).gap - min_gap(-y, -phi).gap; };
    double half = 2e-4, a = 0, b = 0, fa = 0, fb = 0;
    for (;;) {
      a = guess - half;
      b = guess + half;
      fa = f(a);
      fb = f(b);
      if (fa < 0.0 && fb > 0.0) break;
      half *= 2.0;
      if (half > 0.05) return false;
    }
    int side = 0;
    double x = 0.0;
    for (int it = 0; it < 200; ++it) {
      x = (a * fb - b * fa) / (fb - fa);
      const double fx = f(x);
      if (!std::isfinite(fx)) return false;
      if (fx == 0.0 || b - a < 1e-15) break;
      if ((fx > 0.0) == (fb > 0.0)) {
        b = x;
        fb = fx;
        if (side == +1) fa *= 0.5;  // Illinois: halve the retained end's value
        side = +1;
      } else {
        a = x;
        fa = fx;
        if (side == -1) fb *= 0.5;
        side = -1;
      }
      if (std::fabs(fx) < 1e-14) break;
    }
    out = x;
    return true;
  }

  // the contact point of a slot's closest approach `m`; false where its contact normal leans
  // past 89 deg from the axle's vertical (the rail head's side below its widest point, which a
  // wheel above the rail cannot reach: it happens only for a slot that does not touch at that
  // shift, and Hertz's longitudinal curvature, cos(angle - roll)/(2 r), would be negative)
  bool point(double q, double phi, const MinGap& m, double g0, ContactPoint& p) const {
    p = ContactPoint{};
    p.gap = std::max(0.0, m.gap - g0);
    p.wheel_y = m.wheel_y;
    const ProfilePoint w = wheel.at(m.wheel_y);
    p.radius = s.wheel_radius_in + w.z;
    const double uw = 0.5 * s.back_to_back_in + s.flange_back_to_tape_line_in + m.wheel_y;
    p.lateral = q + uw * std::cos(phi) + (p.radius - s.wheel_radius_in) * std::sin(phi);
    p.rail_y = surface.rail_y(p.lateral);
    const ProfilePoint r = rail.at(p.rail_y);
    p.angle = std::atan(r.slope) + cant;
    p.sin_axle_angle = std::sin(p.angle - phi);
    if (!(std::cos(p.angle - phi) > std::cos(89.0 * units::pi / 180.0))) return false;
    // principal relative curvatures (Johnson §4.2, A and B are half the curvature sums): along
    // the track the wheel's cos(gamma)/r (surface of revolution, gamma the angle to the axle)
    // and the straight rail's 0; across, the convexities of both profiles
    const double kappa_w = -w.curvature / std::pow(1.0 + w.slope * w.slope, 1.5);
    const double kappa_r = -r.curvature / std::pow(1.0 + r.slope * r.slope, 1.5);
    const double ca = 0.5 * std::cos(p.angle - phi) / p.radius;
    // conformal contact (relative curvature near zero or negative) is held at A/30
    const double cb = std::max(0.5 * (kappa_w + kappa_r), ca / 30.0);
    const HertzShape h = hertz_shape(ca, cb, s.material);
    p.a_coef = h.a_coef;
    p.b_coef = h.b_coef;
    p.approach_coef = h.approach_coef;
    const KalkerCoefficients k = kalker_coefficients(h.a_coef / h.b_coef, s.material.poisson);
    p.c11 = k.c11;
    p.c22 = k.c22;
    p.c23 = k.c23;
    return true;
  }
};

}  // namespace

void validate(const ContactSetup& s) {
  require_in_range("contact.gauge_in", s.gauge_in, 50.0, 70.0, "in");
  require_in_range("contact.gauge_depth_in", s.gauge_depth_in, 0.1, 1.5, "in");
  require_in_range("contact.rail_cant", s.rail_cant, 0.0, 0.1, "");
  require_in_range("contact.back_to_back_in", s.back_to_back_in, 45.0, 65.0, "in");
  require_in_range("contact.flange_back_to_tape_line_in", s.flange_back_to_tape_line_in, 0.5, 6.0, "in");
  require_in_range("contact.wheel_radius_in", s.wheel_radius_in, 5.0, 40.0, "in");
  require_in_range("contact.y_max_in", s.y_max_in, 0.05, 3.0, "in");
  require_in_range("contact.y_step_in", s.y_step_in, 1e-4, 0.1, "in");
  require_in_range("contact.search_step_in", s.search_step_in, 1e-4, 0.02, "in");
  require_in_range("contact.two_point_tolerance_in", s.two_point_tolerance_in, 0.0, 0.1, "in");
  validate(s.material);
}

ContactTable::ContactTable(ContactSetup setup, std::vector<ContactRow> rows, double wheel_split_y,
                           double flange_max_angle, std::string wheel_source, std::string rail_source)
    : setup_(setup),
      rows_(std::move(rows)),
      wheel_split_y_(wheel_split_y),
      flange_max_angle_(flange_max_angle),
      flange_contact_y_(kInf),
      wheel_source_(std::move(wheel_source)),
      rail_source_(std::move(rail_source)) {
  if (rows_.size() < 2) throw InputError("contact", "a contact table needs at least 2 rows");
  // the axle's shift y -> the table's rail-level shift yc: the inverse of y = yc - r0 sin(roll)
  // while y grows with yc; past the turning point (a flange steeper than atan(2B/r0) being
  // climbed) yc grows with y at slope 1 from the turning point on
  const std::size_t mid = rows_.size() / 2;
  std::size_t turn = rows_.size() - 1;
  for (std::size_t j = mid + 1; j < rows_.size(); ++j)
    if (!(rows_[j].axle_y > rows_[j - 1].axle_y)) {
      turn = j - 1;
      break;
    }
  turn_axle_y_ = rows_[turn].axle_y;
  turn_offset_ = rows_[turn].y - rows_[turn].axle_y;
  const double step = rows_[1].y - rows_[0].y;
  const auto na = static_cast<std::size_t>(std::floor(turn_axle_y_ / step));
  map_step_ = step;
  map_.resize(2 * na + 1);
  std::size_t k = mid;
  for (std::size_t i = na; i < map_.size(); ++i) {  // y >= 0, then mirrored
    const double y = static_cast<double>(i - na) * step;
    while (k + 1 < turn && rows_[k + 1].axle_y < y) ++k;
    const double w = std::clamp((y - rows_[k].axle_y) / (rows_[k + 1].axle_y - rows_[k].axle_y), 0.0, 1.0);
    map_[i] = rows_[k].y + w * (rows_[k + 1].y - rows_[k].y);
    map_[2 * na - i] = -map_[i];
  }
  // Between the grid's last node (na step) and the turning point the grid would extrapolate its
  // last cell, and yc would jump at the turning point (0.00023 in on AAR-1B/136RE at y = 0.34005
  // in, where the 75 deg flange takes the contact: a 1,570 lb step of the rigid law). That
  // sliver is bridged by the exact inverse of the rows' y = yc - r0 sin(roll), which meets the
  // grid's node and the turning point's row: the map is continuous (rail_level_shift).
  const double last_node = static_cast<double>(na) * step;
  std::size_t b = mid;
  while (b + 1 < turn && rows_[b + 1].axle_y <= last_node) ++b;
  if (b + 1 <= turn && rows_[turn].axle_y > last_node && rows_[b].axle_y <= last_node) {
    sliver_from_ = last_node;
    sliver_row_begin_ = b;
    sliver_row_end_ = turn;
  }
  // first shift >= 0 at which the left flange slot takes the contact: gap_F - gap_T crosses 0
  for (std::size_t j = 0; j < rows_.size(); ++j) {
    if (rows_[j].y < 0.0) continue;
    const ContactPoint* p = rows_[j].point[left];
    const double d = p[flange].gap - p[tread].gap;
    if (d > 0.0) continue;
    if (j == 0 || rows_[j - 1].y < 0.0) {
      flange_contact_y_ = rows_[j].axle_y;
    } else {
      const ContactPoint* q = rows_[j - 1].point[left];
      const double d0 = q[flange].gap - q[tread].gap;
      const double w = d0 / (d0 - d);
      flange_contact_y_ = rows_[j - 1].axle_y + (rows_[j].axle_y - rows_[j - 1].axle_y) * w;
    }
    break;
  }
  if (flange_contact_y_ <= 0.0)  // both flanges on their rails with the wheelset centred: no play
    throw InputError("contact", "the wheelset does not fit the gauge: its flanges touch both rails with the wheelset "
                                "centred (gauge " + detail::format_number(setup_.gauge_in) +
                                    " in is too tight for this wheel and rail, back-to-back " +
                                    detail::format_number(setup_.back_to_back_in) + " in)");
}

namespace {
inline double lerp(double a, double b, double w) { return a + w * (b - a); }
inline void lerp_point(const ContactPoint& p, const ContactPoint& q, double w, ContactPoint& o) {
  o.gap = lerp(p.gap, q.gap, w);
  o.angle = lerp(p.angle, q.angle, w);
  o.radius = lerp(p.radius, q.radius, w);
  o.lateral = lerp(p.lateral, q.lateral, w);
  o.wheel_y = lerp(p.wheel_y, q.wheel_y, w);
  o.rail_y = lerp(p.rail_y, q.rail_y, w);
  o.a_coef = lerp(p.a_coef, q.a_coef, w);
  o.b_coef = lerp(p.b_coef, q.b_coef, w);
  o.approach_coef = lerp(p.approach_coef, q.approach_coef, w);
  o.c11 = lerp(p.c11, q.c11, w);
  o.c22 = lerp(p.c22, q.c22, w);
  o.c23 = lerp(p.c23, q.c23, w);
  o.lateral_creep_factor = lerp(p.lateral_creep_factor, q.lateral_creep_factor, w);
  o.sin_axle_angle = lerp(p.sin_axle_angle, q.sin_axle_angle, w);
}
}  // namespace

void ContactTable::lookup(double y, ContactRow& out) const { lookup_sides(y, left, right, out); }

void ContactTable::lookup(double y, Side side, ContactRow& out) const { lookup_sides(y, side, side, out); }

void ContactTable::lookup(double y, Side side, ContactRow& out, SlotSlopes& slopes) const {
  lookup_sides(y, side, side, out, &slopes);
}

void ContactTable::lookup_sides(double y, Side first, Side last_side, ContactRow& out, SlotSlopes* slopes) const {
  const double y0 = rows_.front().y;
  const double step = rows_[1].y - y0;
  const double last = static_cast<double>(rows_.size() - 1);
  double t = (y - y0) / step;
  const bool inside = t > 0.0 && t < last;  // not clamped: past the ends the end row is held
  t = t < 0.0 ? 0.0 : (t > last ? last : t);
  std::size_t i = static_cast<std::size_t>(t);
  if (i > rows_.size() - 2) i = rows_.size() - 2;
  const double w = t - static_cast<double>(i);
  const ContactRow& a = rows_[i];
  const ContactRow& b = rows_[i + 1];
  out.y = lerp(a.y, b.y, w);
  out.rail_level_y = lerp(a.rail_level_y, b.rail_level_y, w);
  out.axle_y = lerp(a.axle_y, b.axle_y, w);
  out.roll = lerp(a.roll, b.roll, w);
  out.height = lerp(a.height, b.height, w);
  out.droll_dy = lerp(a.droll_dy, b.droll_dy, w);
  for (int s = first; s <= last_side; ++s)
    for (int k = 0; k < 2; ++k) lerp_point(a.point[s][k], b.point[s][k], w, out.point[s][k]);
  if (slopes) {
    for (int k = 0; k < 2; ++k) {
      slopes->gap[k] = inside ? (b.point[first][k].gap - a.point[first][k].gap) / step : 0.0;
      slopes->angle[k] = inside ? (b.point[first][k].angle - a.point[first][k].angle) / step : 0.0;
    }
  }
}

double ContactTable::rail_level_shift(double axle_y, double* slope) const {
  const double ay = std::fabs(axle_y);
  double yc, dyc;
  if (ay >= turn_axle_y_) {
    yc = ay + turn_offset_;
    dyc = 1.0;
  } else if (ay > sliver_from_) {  // the last sliver before the turning point, by the rows
    std::size_t k = sliver_row_begin_;
    while (k + 1 < sliver_row_end_ && rows_[k + 1].axle_y <= ay) ++k;
    const ContactRow& a = rows_[k];
    const ContactRow& b = rows_[k + 1];
    dyc = (b.y - a.y) / (b.axle_y - a.axle_y);
    yc = a.y + (ay - a.axle_y) * dyc;
  } else {
    const double na = static_cast<double>(map_.size() / 2);
    const double t = ay / map_step_ + na;
    std::size_t i = static_cast<std::size_t>(t);
    if (i + 1 >= map_.size()) i = map_.size() - 2;
    const double w = t - static_cast<double>(i);
    yc = map_[i] + w * (map_[i + 1] - map_[i]);
    dyc = (map_[i + 1] - map_[i]) / map_step_;
  }
  if (slope) *slope = dyc;
  return axle_y < 0.0 ? -yc : yc;
}

namespace {
// every input of a table as bytes: equal keys, equal tables
void put(std::string& key, double v) {
  char b[sizeof v];
  std::memcpy(b, &v, sizeof v);
  key.append(b, sizeof v);
}
void put(std::string& key, const std::string& text) {
  put(key, static_cast<double>(text.size()));
  key += text;
}
void put(std::string& key, const Profile& p) {  // the fit the table reads (at()), not the raw points
  put(key, p.source());
  put(key, static_cast<double>(p.kind() == ProfileKind::wheel));
  put(key, static_cast<double>(p.node_y().size()));
  for (const auto* v : {&p.node_y(), &p.node_z(), &p.node_slope(), &p.node_curvature()})
    for (double x : *v) put(key, x);
}
}  // namespace

std::shared_ptr<const ContactTable> shared_contact_table(const Profile& wheel, const Profile& rail,
                                                         const ContactSetup& setup) {
  std::string key;
  put(key, wheel);
  put(key, rail);
  for (double v :
       {setup.gauge_in, setup.gauge_depth_in, setup.rail_cant, setup.back_to_back_in, setup.flange_back_to_tape_line_in,
        setup.wheel_radius_in, setup.y_max_in, setup.y_step_in, setup.search_step_in, setup.two_point_tolerance_in,
        setup.material.youngs_modulus_psi, setup.material.poisson})
    put(key, v);
  static std::mutex guard;
  static std::deque<std::pair<std::string, std::shared_ptr<const ContactTable>>> kept;  // newest first
  constexpr std::size_t kKept = 16;
  const auto find = [&]() -> std::shared_ptr<const ContactTable> {
    for (const auto& [k, t] : kept)
      if (k == key) return t;
    return nullptr;
  };
  {
    const std::lock_guard<std::mutex> lock(guard);
    if (auto t = find()) return t;
  }
  // built outside the lock (a second thread may build the same table meanwhile: the first kept wins)
  auto built = std::make_shared<const ContactTable>(build_contact_table(wheel, rail, setup));
  const std::lock_guard<std::mutex> lock(guard);
  if (auto t = find()) return t;
  kept.emplace_front(std::move(key), built);
  if (kept.size() > kKept) kept.pop_back();
  return built;
}

double ContactTable::centred_rolling_radius() const {
  const ContactRow r = at(0.0);
  return primary(r, left).radius;
}

ContactTable build_contact_table(const Profile& wheel, const Profile& rail, const ContactSetup& setup) {
  validate(setup);
  if (wheel.kind() != ProfileKind::wheel) throw InputError(wheel.source(), "is not a wheel profile");
  if (rail.kind() != ProfileKind::rail) throw InputError(rail.source(), "is not a rail profile");
  const Geometry g(wheel, rail, setup);
  const double step = setup.y_step_in, r0 = setup.wheel_radius_in;
  // pass 1 on a grid of rail-level shifts yc (the table's own variable, see min_gap), reaching
  // past y_max so that the axle's shifts y = yc - r0 sin(roll) cover y_max; rows yc_j =
  // (j - half) step exactly, so that the rows of yc and -yc mirror
  const auto half = static_cast<std::size_t>(std::llround((setup.y_max_in + 0.03 * r0) / step));
  const std::size_t n = 2 * half + 1;
  std::vector<ContactRow> rc(n);
  std::vector<double> g0(n), contact_y_left(n), y_axle(n);
  auto solve_row = [&](std::size_t j, double guess) {
    const double yc = (static_cast<double>(j) - static_cast<double>(half)) * step;
    double phi = 0.0;
    if (yc != 0.0 && !g.solve_roll(yc, guess, phi)) return false;
    const MinGap m = g.min_gap(yc, phi);
    if (!std::isfinite(m.gap)) return false;
    rc[j].y = yc;
    rc[j].roll = phi;
    g0[j] = m.gap;
    contact_y_left[j] = m.wheel_y;
    y_axle[j] = yc - r0 * std::sin(phi);
    return true;
  };
  if (!solve_row(half, 0.0))
    throw InputError("contact", "no contact of the centred wheelset with the rails: check the gauge (" +
                                    num(setup.gauge_in) + " in), back-to-back and tape-line distance");
  // outward from 0 on both sides while a solution exists (the wheel still on the rail)
  std::size_t reach = 0;
  for (std::size_t k = 1; k <= half; ++k) {
    if (!solve_row(half + k, rc[half + k - 1].roll) || !solve_row(half - k, rc[half - k + 1].roll)) break;
    reach = k;
  }
  if (reach < 2) throw InputError("contact", "the wheelset finds no contact once shifted laterally");
  const std::size_t lo = half - reach, hi = half + reach;
  for (std::size_t j = lo; j <= hi; ++j) rc[j].height = g0[half] - g0[j];
  // the tread/flange split: the middle of the largest jump of the left contact across the
  // wheel as yc grows from 0 that lands where the wheel's slope angle is 0.35 rad (20 deg) or
  // more (the flange's root or face: a hollow worn tread's contact also jumps across the tread,
  // by over an inch on AAR-1B worn at 1:30 cant, but lands at 7 deg; the jumps onto the shipped
  // flanges land at 63-75 deg); else where the wheel's slope angle reaches 0.6 rad
  double split = wheel.y_min();
  double jump = 0.0;
  for (std::size_t j = half; j < hi; ++j) {
    const double d = std::fabs(contact_y_left[j + 1] - contact_y_left[j]);
    if (d > jump && std::atan(-wheel.at(contact_y_left[j + 1]).slope) >= 0.35) {
      jump = d;
      split = 0.5 * (contact_y_left[j + 1] + contact_y_left[j]);
    }
  }
  if (jump < 0.05) {
    split = wheel.y_min();
    for (const WheelSample& w : g.samples) {
      if (w.y > 0.0) break;
      if (std::atan(-wheel.at(w.y).slope) >= 0.6) split = w.y;
    }
  }
  double flange_angle = 0.0;
  for (const WheelSample& w : g.samples) flange_angle = std::max(flange_angle, std::atan(-wheel.at(w.y).slope));
  const std::size_t is =
      static_cast<std::size_t>(std::lower_bound(g.samples.begin(), g.samples.end(), split,
                                                [](const WheelSample& w, double v) { return w.y < v; }) -
                               g.samples.begin());
  // pass 2: each side's tread and flange slots at the rigid position, outward from 0 while the
  // tread of both wheels is over its rail: far out (a wide reach, for a track that widens) the
  // wheel away from the flange runs its tread off the rail's field side, and the table ends
  // there (the law's lookup holds its last row beyond), as pass 1 ends where the flange climbs off
  std::string off;  // why the first row that could not be built failed
  const auto slots = [&](std::size_t j) {
    for (int side = 0; side < 2; ++side) {
      const double sign = side == left ? 1.0 : -1.0;
      const double q = sign * rc[j].y, phi = sign * rc[j].roll;
      const MinGap t = g.min_gap(q, phi, is, g.samples.size());
      const MinGap f = is > 0 ? g.min_gap(q, phi, 0, is) : MinGap{};
      const double side_g0 = std::min(t.gap, f.gap);
      if (!std::isfinite(t.gap)) {
        off = "the wheel's tread is off the rail at y = " + num(rc[j].y);
        return false;
      }
      if (!g.point(q, phi, t, side_g0, rc[j].point[side][tread])) {
        off = "the wheel's tread meets the rail's side below its head at y = " + num(rc[j].y);
        return false;
      }
      if (!(std::isfinite(f.gap) && g.point(q, phi, f, side_g0, rc[j].point[side][flange]))) {
        // no flange part over the rail, or only past the rail head's side: a copy of the tread
        // that never touches
        rc[j].point[side][flange] = rc[j].point[side][tread];
        rc[j].point[side][flange].gap = 1.0;
      }
    }
    return true;
  };
  std::size_t built = 0;
  if (!slots(half)) throw InputError("contact", off);
  while (built < reach && slots(half + built + 1) && slots(half - built - 1)) ++built;
  if (built < 2) throw InputError("contact", off);
  std::vector<ContactRow> rows(rc.begin() + static_cast<std::ptrdiff_t>(half - built),
                               rc.begin() + static_cast<std::ptrdiff_t>(half + built) + 1);
  for (ContactRow& r : rows) {
    r.rail_level_y = r.y;
    r.axle_y = r.y - r0 * std::sin(r.roll);
  }
  // roll rate per rail-level shift, and the lateral creepage factors that use it: the contact
  // point moves sideways at ydot_c + (r - r0) roll_dot (ydot_c the rail-level rate)
  for (std::size_t j = 0; j < rows.size(); ++j) {
    const std::size_t a = j == 0 ? 0 : j - 1, b = j + 1 < rows.size() ? j + 1 : j;
    rows[j].droll_dy = (rows[b].roll - rows[a].roll) / (rows[b].y - rows[a].y);
    for (auto& side : rows[j].point)
      for (ContactPoint& p : side)
        p.lateral_creep_factor = (1.0 + (p.radius - r0) * rows[j].droll_dy) / std::cos(p.angle);
  }
  return ContactTable(setup, std::move(rows), split, flange_angle, wheel.source(), rail.source());
}

std::string contact_table_csv(const ContactTable& table) {
  std::ostringstream o;
  o.imbue(std::locale::classic());  // a CSV file: "0.5" whatever the program's locale
  o.precision(9);
  o << "y_in,delta_r_in,contact_angle_left_rad,contact_angle_right_rad,roll_rad,height_in,rail_level_y_in,"
       "wheel_y_left_in,rail_y_left_in,contact_lateral_left_in,radius_left_in,flange_gap_left_in,"
       "flange_angle_left_rad,two_point_left,"
       "wheel_y_right_in,rail_y_right_in,contact_lateral_right_in,radius_right_in,flange_gap_right_in,"
       "flange_angle_right_rad,two_point_right,a_coef_left,b_coef_left,a_coef_right,b_coef_right\n";
  const double tol = table.setup().two_point_tolerance_in;
  for (const ContactRow& r : table.rows()) {
    const ContactPoint& l = primary(r, left);
    const ContactPoint& rr = primary(r, right);
    const int two_l = r.point[left][tread].gap <= tol && r.point[left][flange].gap <= tol;
    const int two_r = r.point[right][tread].gap <= tol && r.point[right][flange].gap <= tol;
    o << r.axle_y << ',' << (l.radius - rr.radius) << ',' << l.angle << ',' << rr.angle << ',' << r.roll << ','
      << r.height << ',' << r.rail_level_y << ',' << l.wheel_y << ',' << l.rail_y << ',' << l.lateral << ',' << l.radius
      << ',' << r.point[left][flange].gap << ',' << r.point[left][flange].angle << ',' << two_l << ',' << rr.wheel_y
      << ',' << rr.rail_y << ',' << rr.lateral << ',' << rr.radius << ',' << r.point[right][flange].gap << ','
      << r.point[right][flange].angle << ',' << two_r << ',' << l.a_coef << ',' << l.b_coef << ',' << rr.a_coef << ','
      << rr.b_coef << '\n';
  }
  return o.str();
}

}  // namespace simcar::contact
