// Tests of the profile-based contact module (contact/): the profile loader's checks, the
// contact-geometry tables (a cone on a round rail head; mirror symmetry), Hertz and Kalker
// against published values, FASTSIM against CONTACT's published example and against the
// linear theory and full slip, and the drop-in law's continuity and mirror.
#include <catch2/catch.hpp>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <fstream>
#include <limits>
#include <locale>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "simcar/contact/creep.hpp"
#include "simcar/contact/geometry.hpp"
#include "simcar/contact/hertz.hpp"
#include "simcar/contact/law.hpp"
#include "simcar/contact/profile.hpp"
#include "simcar/core/error.hpp"
#include "simcar/core/math.hpp"

using namespace simcar;
using namespace simcar::contact;

namespace {

const std::string kProfiles = SIMCAR_PROFILE_DIR;

// A profile CSV in memory, parsed as file "t.csv".
Profile parse(const std::string& text, ProfileKind kind = ProfileKind::wheel) {
  std::istringstream in(text);
  return read_profile(in, "t.csv", kind);
}

// Points every 0.05 in from y0 to y1 on the line z = z0 + slope y.
std::string points_csv(double y0, double y1, double z0, double slope) {
  std::ostringstream o;
  o << "y_in,z_in\n";
  for (double y = y0; y < y1 + 1e-9; y += 0.05) o << y << ',' << z0 + slope * y << '\n';
  return o.str();
}

std::string cone_csv(double slope) {
  std::ostringstream o;
  o << "y_in,z_in\n";
  for (int i = -100; i <= 150; ++i) o << 0.02 * i << ',' << -slope * 0.02 * i << '\n';
  return o.str();
}

// A coned wheel (tan alpha = 0.05) with a 60 deg flange inside y = -0.8 in, and a round rail
// head of radius 1 in: the pair of the cone test.
Profile cone_wheel(double tan_alpha) {
  std::vector<double> y, z;
  const double kink = -0.8, zk = -tan_alpha * kink, steep = std::tan(60.0 * 3.14159265358979 / 180.0);
  for (double v = kink - (1.0 - zk) / steep; v < 3.0 + 1e-9; v += 0.005) {
    y.push_back(v);
    z.push_back(v >= kink ? -tan_alpha * v : zk + (kink - v) * steep);
  }
  return make_profile("cone", ProfileKind::wheel, y, z);
}
Profile round_rail(double radius) {
  std::vector<double> y, z;
  for (double v = -0.95; v < 0.95 + 1e-9; v += 0.005) {
    y.push_back(v);
    z.push_back(-(radius - std::sqrt(radius * radius - v * v)));
  }
  return make_profile("round", ProfileKind::rail, y, z);
}

std::shared_ptr<const ContactTable> aar_on_136() {
  static const auto table = std::make_shared<const ContactTable>(
      build_contact_table(load_profile(kProfiles + "/wheel-aar1b-new.csv", ProfileKind::wheel),
                          load_profile(kProfiles + "/rail-136re.csv", ProfileKind::rail)));
  return table;
}

ProfileLaw aar_law() {
  ProfileLawParams p;
  p.nominal_semi_clearance_in = 0.325;
  return make_profile_law(aar_on_136(), p);
}

wheelrail::WheelsetState state(double y, double psi) {
  wheelrail::WheelsetState w;
  w.y = y;
  w.psi = psi;
  w.speed = 264.0;
  w.load_left = w.load_right = 32875.0;
  w.semi_clearance = 0.325;
  return w;
}

}  // namespace

TEST_CASE("profile loader: each malformed file is an InputError naming the file and line", "[contact][profile]") {
  using Catch::Matchers::Contains;
  CHECK_THROWS_WITH(parse(""), Contains("t.csv") && Contains("empty"));
  CHECK_THROWS_WITH(parse("y,z\n0,0\n"), Contains("t.csv:1") && Contains("y_in,z_in"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n"), Contains("no data points"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-1,0\n0,nan\n1,0\n"), Contains("t.csv:3") && Contains("not a finite number"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-1,0\n0\n1,0\n"), Contains("t.csv:3") && Contains("found 1"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-1,0\n0,0,7\n1,0\n"), Contains("t.csv:3") && Contains("found 3"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-1,0\n0,abc\n1,0\n"), Contains("t.csv:3") && Contains("not a number"));
  // comments and blank lines are skipped, so line numbers count them
  CHECK_THROWS_WITH(parse("# note\n\ny_in,z_in\n-0.1,0\n-0.2,0\n0.5,0\n"),
                    Contains("t.csv:5") && Contains("increase strictly"));
  // a polyline that doubles back and crosses itself
  CHECK_THROWS_WITH(parse("y_in,z_in\n-0.5,0\n0.5,0.01\n0.0,0.2\n0.1,-0.2\n0.6,0\n"),
                    Contains("crosses itself") && Contains("t.csv:"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-0.1,0\n0,0\n0.1,0\n0.35,0\n0.45,0\n"),
                    Contains("t.csv:5") && Contains("too coarse"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-25.4,0\n0,0\n25.4,0\n"), Contains("t.csv:2") && Contains("millimetres"));
  CHECK_THROWS_WITH(parse("y_in,z_in\n-0.1,0\n0,0\n0.1,0\n"), Contains("spans only"));
  CHECK_THROWS_WITH(parse(points_csv(0.1, 0.7, 0.0, 0.0)), Contains("must span its reference"));
  // a wheel whose z is not 0 at the tape line; a rail whose crown is not at z = 0
  CHECK_THROWS_WITH(parse(points_csv(-0.5, 0.5, 0.5, 0.0)), Contains("tape line"));
  CHECK_THROWS_WITH(parse(points_csv(-0.5, 0.5, -0.5, 0.0), ProfileKind::rail),
                    Contains("t.csv:") && Contains("crown"));
  CHECK_THROWS_WITH(load_profile("/nonexistent/w.csv", ProfileKind::wheel), Contains("/nonexistent/w.csv"));
}

TEST_CASE("profile smoothing reproduces a straight cone exactly", "[contact][profile]") {
  const Profile p = parse(cone_csv(0.05));
  for (double y = -1.9; y < 2.9; y += 0.0137) {
    const ProfilePoint q = p.at(y);
    CHECK(q.z == Approx(-0.05 * y).margin(1e-12));
    CHECK(q.slope == Approx(-0.05).margin(1e-10));
    CHECK(q.curvature == Approx(0.0).margin(1e-8));
  }
}

TEST_CASE("the shipped profiles load and the smoothing moves no point by more than 0.001 in", "[contact][profile]") {
  for (const char* name : {"wheel-aar1b-new.csv", "wheel-aar1b-worn.csv"})
    CHECK(load_profile(kProfiles + "/" + name, ProfileKind::wheel).smoothing_deviation() < 1e-3);
  for (const char* name : {"rail-132re.csv", "rail-136re.csv"})
    CHECK(load_profile(kProfiles + "/" + name, ProfileKind::rail).smoothing_deviation() < 1e-3);
}

TEST_CASE("a cone on a round rail head: delta r = 2 y tan(alpha) until the flange", "[contact][geometry]") {
  // For a cone the contact moves on the wheel as fast as the wheelset, less the roll's swing
  // of the rail contact around the head (radius R): y_wR - y_wL = 2 (yc + R cos(a) sin(roll))
  // / cos(roll), yc the rail-level shift, so delta r = tan(a) times that. Since roll ~ tan(a)
  // yc / B, the plain 2 yc tan(a) is within R tan(a)/B = 0.17 % of it (R = 1 in).
  const double ta = 0.05;
  ContactSetup s;
  s.rail_cant = 0.0;
  s.y_max_in = 0.6;
  const ContactTable t = build_contact_table(cone_wheel(ta), round_rail(1.0), s);
  REQUIRE(std::isfinite(t.flange_contact_y()));
  int checked = 0;
  for (const ContactRow& r : t.rows()) {
    if (r.y == 0.0) continue;
    const double dr = primary(r, left).radius - primary(r, right).radius;
    const double a = std::atan(ta);
    const double exact = ta * 2.0 * (r.rail_level_y + std::cos(a) * std::sin(r.roll)) / std::cos(r.roll);
    if (std::fabs(r.rail_level_y) > t.rail_level_shift(t.flange_contact_y()) - 0.01) continue;
    CHECK(dr == Approx(exact).margin(2e-6));
    CHECK(dr == Approx(2.0 * r.rail_level_y * ta).epsilon(0.002));
    // the contact angle on the tread is the cone's plus the roll's (left) / minus (right)
    CHECK(primary(r, left).angle == Approx(a + r.roll).margin(1e-5));
    ++checked;
  }
  CHECK(checked > 40);  // the rows before the flange: |yc| up to about 0.12 in
  // past the flange contact the flange slot carries the contact, at about 60 deg
  const ContactRow beyond = t.at(t.rail_level_shift(t.flange_contact_y()) + 0.003);
  CHECK(beyond.point[left][flange].gap == Approx(0.0).margin(1e-4));
}

TEST_CASE("symmetric profiles mirror exactly: delta r odd, angles swap, roll odd", "[contact][geometry]") {
  const ContactTable& t = *aar_on_136();
  const auto& rows = t.rows();
  const std::size_t n = rows.size();
  REQUIRE(n % 2 == 1);
  for (std::size_t i = 0; i < n; ++i) {
    const ContactRow &a = rows[i], &b = rows[n - 1 - i];
    CHECK(a.y == -b.y);
    CHECK(a.roll == Approx(-b.roll).margin(1e-12));
    CHECK(a.height == Approx(b.height).margin(1e-12));
    const double dra = primary(a, left).radius - primary(a, right).radius;
    const double drb = primary(b, left).radius - primary(b, right).radius;
    CHECK(dra == Approx(-drb).margin(1e-11));
    for (int k = 0; k < 2; ++k) {
      CHECK(a.point[left][k].angle == Approx(b.point[right][k].angle).margin(1e-11));
      CHECK(a.point[left][k].gap == Approx(b.point[right][k].gap).margin(1e-11));
      CHECK(a.point[left][k].lateral == Approx(b.point[right][k].lateral).margin(1e-11));
    }
  }
  // the new AAR-1B-like wheel's flange: 75 deg
  CHECK(t.flange_max_angle() * 180.0 / 3.14159265358979 == Approx(75.0).margin(0.2));
}

TEST_CASE("a one-side lookup is the whole row's lookup on that side (between rows and past the ends)",
          "[contact][geometry]") {
  const ContactTable& t = *aar_on_136();
  const double step = t.rows()[1].y - t.rows()[0].y;
  for (double y :
       {t.y_min() - 0.1, t.y_min() + 0.37 * step, -0.3123, 0.0, 0.2871, t.y_max() - 0.61 * step, t.y_max() + 1.0}) {
    const ContactRow whole = t.at(y);
    for (Side side : {left, right}) {
      INFO("y " << y << " side " << side);
      ContactRow one;
      t.lookup(y, side, one);
      CHECK(one.y == whole.y);
      CHECK(one.roll == whole.roll);
      CHECK(one.height == whole.height);
      CHECK(one.droll_dy == whole.droll_dy);
      for (int k = 0; k < 2; ++k) {
        const ContactPoint &a = one.point[side][k], &b = whole.point[side][k];
        CHECK(a.gap == b.gap);
        CHECK(a.angle == b.angle);
        CHECK(a.radius == b.radius);
        CHECK(a.lateral == b.lateral);
        CHECK(a.approach_coef == b.approach_coef);
        CHECK(a.c23 == b.c23);
        CHECK(a.sin_axle_angle == b.sin_axle_angle);
        CHECK(one.point[1 - side][k].gap == 0.0);  // the other side untouched (as constructed)
      }
    }
  }
}

TEST_CASE("a lookup's slot slopes are the interpolation's rates within a cell, 0 past the ends",
          "[contact][geometry]") {
  // the rates the profile law's Newton step on the rail's give uses (law.cpp): gap and angle
  // are linear within a cell, so a difference inside the cell is exact to roundoff
  const ContactTable& t = *aar_on_136();
  const double step = t.rows()[1].y - t.rows()[0].y;
  const double eps = 1e-4 * step;
  for (double y : {t.y_min() + 0.37 * step, -0.3123, 0.0061, 0.2871, 0.3412, t.y_max() - 0.61 * step}) {
    for (Side side : {left, right}) {
      INFO("y " << y << " side " << side);
      ContactRow row, lo, hi;
      ContactTable::SlotSlopes slopes;
      t.lookup(y, side, row, slopes);
      t.lookup(y - eps, side, lo);
      t.lookup(y + eps, side, hi);
      ContactRow plain;
      t.lookup(y, side, plain);
      for (int k = 0; k < 2; ++k) {
        CHECK(row.point[side][k].gap == plain.point[side][k].gap);
        const double dg = (hi.point[side][k].gap - lo.point[side][k].gap) / (2.0 * eps);
        const double da = (hi.point[side][k].angle - lo.point[side][k].angle) / (2.0 * eps);
        CHECK(slopes.gap[k] == Approx(dg).epsilon(1e-6).margin(1e-9));
        CHECK(slopes.angle[k] == Approx(da).epsilon(1e-6).margin(1e-9));
      }
    }
  }
  // past either end the lookup holds the end row: nothing changes with y
  for (double y : {t.y_min() - 0.05, t.y_max() + 0.05}) {
    ContactRow row;
    ContactTable::SlotSlopes slopes;
    t.lookup(y, left, row, slopes);
    for (int k = 0; k < 2; ++k) {
      CHECK(slopes.gap[k] == 0.0);
      CHECK(slopes.angle[k] == 0.0);
    }
  }
}

namespace {
// CONTACT's reference output for the Manchester benchmark, case A-2.2 (tests/data/mbench/README.md)
struct ContactCase {
  double y_mm, yaw, roll, rise_mm, flanging_lateral_mm, flanging_angle, flanging_wheel_y_mm, other_lateral_mm,
      other_angle, other_wheel_y_mm, flanging_normal_n, flanging_approach_mm;
};
std::vector<ContactCase> contact_reference() {
  std::ifstream in(std::string(SIMCAR_SOURCE_DIR) + "/tests/data/mbench/contact_reference.csv");
  REQUIRE(in);
  std::vector<ContactCase> out;
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream fields(line);
    ContactCase c{};
    fields >> c.y_mm >> c.yaw >> c.roll >> c.rise_mm >> c.flanging_lateral_mm >> c.flanging_angle >>
        c.flanging_wheel_y_mm >> c.other_lateral_mm >> c.other_angle >> c.other_wheel_y_mm >> c.flanging_normal_n >>
        c.flanging_approach_mm;
    REQUIRE(fields);
    out.push_back(c);
  }
  return out;
}
}  // namespace

// The peer check of issue #17 for contact geometry: S1002 on UIC60 at 1:40, simcar's rigid,
// unyawed table against CONTACT's elastic solution of the yawed wheelset (10 kN a wheel, yaw
// 2.4 mrad per mm of shift). Where the contact point moves smoothly with the shift the two agree
// closely; where it jumps (the nearly conformal centre, the step to the flange root, the flange)
// the elastic patch spans the jump and its reference point lies between the rigid ones, so
// there the test asks only that the jumps fall between the same shifts. The bounds are the
// agreement found (docs/contact.md, Peer comparison), rounded up: a change to the geometry that
// moves it fails.
TEST_CASE("contact geometry against CONTACT on the Manchester benchmark (S1002 on UIC60 1:40)",
          "[contact][geometry]") {
  const std::string dir = std::string(SIMCAR_SOURCE_DIR) + "/tests/data/mbench";
  ContactSetup setup;
  setup.gauge_in = 1435.0 / 25.4;
  setup.gauge_depth_in = 14.0 / 25.4;
  setup.rail_cant = 0.0;  // the rail profile is already inclined
  setup.back_to_back_in = 1360.0 / 25.4;
  setup.flange_back_to_tape_line_in = 70.0 / 25.4;
  setup.wheel_radius_in = 460.0 / 25.4;
  setup.y_max_in = 0.6;
  setup.material.poisson = 0.28;  // CONTACT's: G = 82,000 N/mm^2, so E = 2 G (1 + nu)
  setup.material.youngs_modulus_psi = 2.0 * 82000.0 * 1.28 / 6.894757e-3;
  const ContactTable t = build_contact_table(load_profile(dir + "/wheel-s1002.csv", ProfileKind::wheel),
                                             load_profile(dir + "/rail-uic60-1in40.csv", ProfileKind::rail), setup);
  const std::vector<ContactCase> ref = contact_reference();
  REQUIRE(ref.size() == 21);
  const double height0 = t.at(0.0).height;
  struct Ours {
    double flanging_lateral_mm, flanging_angle, other_lateral_mm, other_angle, roll, rise_mm, approach_mm;
  };
  std::vector<Ours> ours;
  for (const ContactCase& c : ref) {
    const ContactRow row = t.at(t.rail_level_shift(c.y_mm / 25.4));  // toward simcar's left rail
    const ContactPoint &f = primary(row, left), &o = primary(row, right);
    // Hertz's approach at CONTACT's normal force (N to lb)
    const double approach_mm = f.approach_coef * std::pow(c.flanging_normal_n / 4.4482216, 2.0 / 3.0) * 25.4;
    ours.push_back({f.lateral * 25.4, f.angle, o.lateral * 25.4, o.angle, std::fabs(row.roll),
                    (row.height - height0) * 25.4, approach_mm});
  }
  int smooth = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    const ContactCase& c = ref[i];
    const Ours& m = ours[i];
    INFO("shift " << c.y_mm << " mm: flanging wheel at " << m.flanging_lateral_mm << " mm (CONTACT "
                  << c.flanging_lateral_mm << "), angle " << m.flanging_angle << " (" << c.flanging_angle
                  << "); other wheel at " << m.other_lateral_mm << " (" << c.other_lateral_mm << "), angle "
                  << m.other_angle << " (" << c.other_angle << "); roll " << m.roll << " (" << c.roll << "); rise "
                  << m.rise_mm << " (" << c.rise_mm << "); approach " << m.approach_mm << " ("
                  << c.flanging_approach_mm << ")");
    // the contact's jumps: between the same shifts in both codes
    if (i > 0) {
      const bool jumps = std::fabs(c.flanging_lateral_mm - ref[i - 1].flanging_lateral_mm) > 5.0;
      CHECK((std::fabs(m.flanging_lateral_mm - ours[i - 1].flanging_lateral_mm) > 5.0) == jumps);
    }
    // a smooth case: CONTACT's contact moves by less than 1.5 mm to each neighbour
    bool is_smooth = true;
    for (std::size_t j : {i - 1, i + 1})
      if (j < ref.size() && std::fabs(ref[j].flanging_lateral_mm - c.flanging_lateral_mm) > 1.5) is_smooth = false;
    if (!is_smooth) continue;
    ++smooth;
    CHECK(m.flanging_lateral_mm == Approx(c.flanging_lateral_mm).margin(0.1));
    CHECK(m.flanging_angle == Approx(c.flanging_angle).epsilon(0.01));
    CHECK(m.other_lateral_mm == Approx(c.other_lateral_mm).margin(0.25));
    CHECK(m.other_angle == Approx(c.other_angle).epsilon(0.05));
    CHECK(m.roll == Approx(c.roll).epsilon(0.05));
    CHECK(m.rise_mm == Approx(c.rise_mm).margin(0.1));
    CHECK(m.approach_mm == Approx(c.flanging_approach_mm).epsilon(0.01));
  }
  CHECK(smooth == 14);  // 1.5-4.0, 5.5 and 7.0-10.0 mm
}

TEST_CASE("the contact CSV has the required columns and one line per row", "[contact][geometry]") {
  const ContactTable& t = *aar_on_136();
  const std::string csv = contact_table_csv(t);
  const std::string header = csv.substr(0, csv.find('\n'));
  CHECK(header.rfind("y_in,delta_r_in,contact_angle_left_rad,contact_angle_right_rad,roll_rad", 0) == 0);
  std::size_t lines = 0;
  for (char c : csv) lines += c == '\n';
  CHECK(lines == t.rows().size() + 1);
}

TEST_CASE("Kalker's coefficients: the table's nodes and values of Table E.3", "[contact][kalker]") {
  // the interpolation passes through every tabulated entry
  const double nus[3] = {0.0, 0.25, 0.5};
  for (int wide = 0; wide < 2; ++wide)
    for (int row = 1; row <= 10; ++row)
      for (int nu = 0; nu < 3; ++nu) {
        const double g = 0.1 * row;
        const KalkerCoefficients c = kalker_coefficients(wide ? 1.0 / g : g, nus[nu]);
        CHECK(c.c11 == Approx(kalker_table_entry(0, wide, row, nu)).epsilon(1e-12));
        CHECK(c.c22 == Approx(kalker_table_entry(1, wide, row, nu)).epsilon(1e-12));
        CHECK(c.c23 == Approx(kalker_table_entry(2, wide, row, nu)).epsilon(1e-12));
      }
  // spot values as printed in Kalker (1990), Table E.3
  CHECK(kalker_coefficients(1.0, 0.25).c11 == Approx(4.12));
  CHECK(kalker_coefficients(1.0, 0.25).c22 == Approx(3.67));
  CHECK(kalker_coefficients(1.0, 0.25).c23 == Approx(1.47));
  CHECK(kalker_coefficients(0.1, 0.5).c11 == Approx(4.85));
  CHECK(kalker_coefficients(10.0, 0.5).c22 == Approx(16.0));
  CHECK(kalker_coefficients(5.0, 0.0).c23 == Approx(5.72));
  // nu = 0: C11 = C22 at every ellipse (the two columns of the table coincide)
  for (double g = 0.1; g < 10.0; g *= 1.3)
    CHECK(kalker_coefficients(g, 0.0).c11 == Approx(kalker_coefficients(g, 0.0).c22).epsilon(1e-12));
  // between nodes: linear in g
  CHECK(kalker_coefficients(0.55, 0.25).c11 == Approx(0.5 * (3.62 + 3.72)).epsilon(1e-12));
}

TEST_CASE("Hertz: a sphere, and CONTACT's published ellipse", "[contact][hertz]") {
  // equal curvatures 1/(2R): a = b = (3 N R / (4 E*))^(1/3), approach a^2/R (Johnson 4.22)
  const Material m;
  const double r = 10.0, n = 30000.0;
  const HertzShape s = hertz_shape(0.5 / r, 0.5 / r, m);
  const double a = std::cbrt(3.0 * n * r / (4.0 * m.contact_modulus()));
  CHECK(s.a_coef * std::cbrt(n) == Approx(a).epsilon(1e-9));
  CHECK(s.b_coef * std::cbrt(n) == Approx(a).epsilon(1e-9));
  CHECK(s.approach_coef * std::pow(n, 2.0 / 3.0) == Approx(a * a / r).epsilon(1e-9));
  // CONTACT's example fastsim.inp (its reference output): curvatures A1 = 0.8464e-3,
  // B1 = 0.2406e-2 /mm, FN = 82,000 N, G = 82,000 N/mm^2, nu = 0.28 give semi-axes 8.000 and
  // 4.000 mm and the approach 9.266e-2 mm
  const Material steel_mm{2.0 * 82000.0 * 1.28, 0.28};
  const HertzShape e = hertz_shape(0.8464e-3, 0.2406e-2, steel_mm);
  CHECK(e.a_coef * std::cbrt(82000.0) == Approx(8.000).margin(5e-4));
  CHECK(e.b_coef * std::cbrt(82000.0) == Approx(4.000).margin(5e-4));
  CHECK(e.approach_coef * std::pow(82000.0, 2.0 / 3.0) == Approx(9.266e-2).margin(5e-5));
  CHECK_THROWS_AS(hertz_shape(0.0, 1.0, m), InputError);
}

TEST_CASE("FASTSIM: linear theory at small creepage, mu N at full slip", "[contact][fastsim]") {
  const Ellipse e{0.25, 0.2};
  const double g = 11.5e6, n = 30000.0, mu = 0.4;
  const KalkerCoefficients c = kalker_coefficients(e.a / e.b, 0.3);
  // small creepages, one at a time: the traction is linear in x on each strip (exact under the
  // midpoint rule), the strip sum is a midpoint rule in y, off by 1/(2 ny^2) to leading order;
  // bounded here by twice that
  const int ny = 40;
  const CreepForce lx = linear_creep(e, g, c, 1e-7, 0.0, 0.0);
  const CreepForce ly = linear_creep(e, g, c, 0.0, 1e-7, 0.0);
  const CreepForce ls = linear_creep(e, g, c, 0.0, 0.0, 1e-7);
  CHECK(fastsim(e, n, mu, g, c, 1e-7, 0.0, 0.0, 20, ny).fx == Approx(lx.fx).epsilon(1.0 / (ny * ny)));
  CHECK(fastsim(e, n, mu, g, c, 0.0, 1e-7, 0.0, 20, ny).fy == Approx(ly.fy).epsilon(1.0 / (ny * ny)));
  // spin: the traction is quadratic in x, the midpoint rule adds 1/(4 nx^2) in x
  CHECK(fastsim(e, n, mu, g, c, 0.0, 0.0, 1e-7, 40, ny).fy == Approx(ls.fy).epsilon(1.0 / (ny * ny)));
  // the weighted flexibility is the three-flexibility one for a single creepage
  CHECK(fastsim(e, n, mu, g, c, 0.0, 1e-7, 0.0, 20, ny, Flexibility::weighted).fy ==
        Approx(fastsim(e, n, mu, g, c, 0.0, 1e-7, 0.0, 20, ny).fy).epsilon(1e-12));
  // full slip: the whole area slides, |F| = mu N (the midpoint rules in x and y integrate
  // the parabolic pressure to N within 1/nx^2 + 1/ny^1.5); with one flexibility the traction
  // follows the slip, so F is along the creepage (with three, along (xi/L1, eta/L2): a known
  // flaw of the three-flexibility variant that CONTACT's blending removes)
  const CreepForce big = fastsim(e, n, mu, g, c, 0.3, 0.4, 0.0, 100, 200, Flexibility::weighted);
  CHECK(std::hypot(big.fx, big.fy) == Approx(mu * n).epsilon(5e-4));
  CHECK(big.fx / big.fy == Approx(0.3 / 0.4).epsilon(1e-9));
  CHECK(fastsim(e, 0.0, mu, g, c, 0.01, 0.0, 0.0).fx == 0.0);
}

TEST_CASE("FASTSIM converges to the strip solution of the simplified theory", "[contact][fastsim]") {
  // pure longitudinal creepage: each strip carries mu N_strip (1 - (1 - s)^3) (derived in
  // docs/contact.md); FASTSIM with 200 elements a strip is first order in 1/nx
  const Ellipse e{0.3, 0.25};
  const double g = 11.5e6, n = 30000.0, mu = 0.35;
  const KalkerCoefficients c = kalker_coefficients(e.a / e.b, 0.3);
  for (double xi : {2e-4, 5e-4, 1e-3, 2e-3, 5e-3}) {
    const double ref = simplified_theory_longitudinal(e, n, mu, g, c.c11, xi);
    CHECK(fastsim(e, n, mu, g, c, xi, 0.0, 0.0, 200, 200).fx == Approx(ref).epsilon(2e-3));
  }
}

TEST_CASE("FASTSIM against CONTACT's published example (user guide, example fastsim)", "[contact][fastsim]") {
  // CONTACT's example: a = 8, b = 4 mm, FN = 82,000 N, G = 82,000 N/mm^2, nu = 0.28, mu = 0.3,
  // eta = -0.000625, phi = 0.000625 /mm. Its FASTSIM (three flexibilities, parabolic bound)
  // gives FY/(mu FN) = -0.6118 on 44 x 44 and -0.6359 on 220 x 220 elements; the two are
  // first order in the element size, so its converged value is -0.6419 (Richardson). Its
  // flexibilities are Kalker's blended toward one combined L with the weight
  // |(xi, eta)|/|(mu N/(c^2 G C11), mu N/(c^2 G C22))|/3 (CONTACT's m_hertz.f90, simpflex);
  // with that blending simcar's FASTSIM gives the same value to 0.1 %.
  const double a = 8.0, b = 4.0, g = 82000.0, n = 82000.0, mu = 0.3, xi = 0.0, eta = -0.000625, phi = 0.000625;
  const KalkerCoefficients c = kalker_coefficients(a / b, 0.28);
  double l1 = 8 * a / (3 * c.c11 * g), l2 = 8 * a / (3 * c.c22 * g),
         l3 = 3.14159265358979 * a * std::sqrt(a / b) / (4 * c.c23 * g);
  const double f43 = 3.0 * 3.14159265358979 * a / 32.0;  // (pi a^2/4) / (8a/3)
  const double lc = (xi * xi + eta * eta + (phi * f43) * (phi * f43)) /
                    (xi * xi / l1 + eta * eta / l2 + (phi * f43) * (phi * f43) / l3);
  const double c2 = a * b;
  const double ck = mu * n / (c2 * g * c.c11), ce = mu * n / (c2 * g * c.c22);
  const double w = std::min(1.0, std::sqrt((xi * xi + eta * eta) / (ck * ck + ce * ce)) / 3.0);
  l1 = (1 - w) * l1 + w * lc;
  l2 = (1 - w) * l2 + w * lc;
  l3 = (1 - w) * l3 + w * lc;
  const KalkerCoefficients blended{8 * a / (3 * l1 * g), 8 * a / (3 * l2 * g),
                                   3.14159265358979 * a * std::sqrt(a / b) / (4 * l3 * g)};
  const double contact_converged = -0.6359 + (-0.6359 - -0.6118) / 4.0;
  CHECK(contact_converged == Approx(-0.6419).margin(1e-4));
  const CreepForce f = fastsim({a, b}, n, mu, g, blended, xi, eta, phi, 200, 200);
  CHECK(f.fy / (mu * n) == Approx(contact_converged).epsilon(2e-3));
  // Kalker's own three flexibilities (no blending): 0.9 % above
  const CreepForce k = fastsim({a, b}, n, mu, g, c, xi, eta, phi, 200, 200);
  CHECK(k.fy / (mu * n) == Approx(-0.648).margin(1e-3));
}

TEST_CASE("cube_root is std::cbrt within 3 ulp over the doubles, and std::cbrt outside them", "[contact][math]") {
  // the profile law's load split uses it (law.cpp); random magnitudes from 1e-300 to 1e300 and
  // mantissas at every 1/1000 over exponents -100..100, as the scratch check that set the bound
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> decade(-300.0, 300.0);
  double worst = 0.0;
  for (int k = 0; k < 400000; ++k) {
    const double x = k % 2 ? std::pow(10.0, decade(gen)) : std::ldexp(1.0 + (k % 1000) / 1000.0, (k / 2) % 201 - 100);
    const double ref = std::cbrt(x);
    worst = std::max(worst, std::fabs(cube_root(x) - ref) / ref);
  }
  CHECK(worst <= 3.0 * std::numeric_limits<double>::epsilon());
  CHECK(cube_root(27.0) == Approx(3.0).epsilon(1e-15));
  CHECK(cube_root(0.0) == 0.0);
  CHECK(cube_root(-8.0) == -2.0);
  CHECK(cube_root(1e-310) == std::cbrt(1e-310));  // subnormal: std::cbrt
  CHECK(std::isinf(cube_root(std::numeric_limits<double>::infinity())));
  CHECK(std::isnan(cube_root(std::nan(""))));
}

TEST_CASE("cubic saturation: linear at small force, mu N from beta = 3", "[contact][creep]") {
  const CreepForce lin{300.0, -400.0, 0.0};
  CHECK(cubic_saturation(lin, 1e9).fx == Approx(300.0).epsilon(1e-6));
  const CreepForce sat = cubic_saturation(lin, 500.0 / 3.0);  // beta = 3
  CHECK(std::hypot(sat.fx, sat.fy) == Approx(500.0 / 3.0).epsilon(1e-12));
  const CreepForce more = cubic_saturation(CreepForce{3000.0, -4000.0, 0.0}, 500.0 / 3.0);
  CHECK(std::hypot(more.fx, more.fy) == Approx(500.0 / 3.0).epsilon(1e-12));
  CHECK(more.fx / more.fy == Approx(-0.75));
}

TEST_CASE("profile law: centred wheelset at rest gives no net force and no moment", "[contact][law]") {
  const ProfileLaw law = aar_law();
  ContactDetail d;
  const wheelrail::WheelsetForces f = wheelset_forces(law, state(0.0, 0.0), &d);
  CHECK(f.net_force() == Approx(0.0).margin(1e-6));
  CHECK(f.yaw_moment == Approx(0.0).margin(1e-6));
  CHECK(f.flanging == 0);
  // the only creepage is the spin of the coned tread, -sin(angle)/r on the left (r = rolling
  // radius); each wheel pushes its rail outward by N sin(angle) less its creep force's share
  const ContactRow row0 = aar_on_136()->at(0.0);
  const ContactPoint& p = primary(row0, left);
  CHECK(d.xi[left][tread] == Approx(0.0).margin(1e-12));
  CHECK(d.eta[left][tread] == Approx(0.0).margin(1e-12));
  CHECK(d.spin[left][tread] == Approx(-std::sin(p.angle) / p.radius).epsilon(1e-9));
  const double n = d.normal[left][tread];
  CHECK(n * std::cos(p.angle) + d.ft[left][tread] * std::sin(p.angle) == Approx(32875.0).epsilon(2e-3));
  CHECK(f.force_left == Approx(n * std::sin(p.angle) - d.ft[left][tread] * std::cos(p.angle)).epsilon(1e-12));
}

TEST_CASE("profile law: gravitational stiffness restores, and the mirror is exact", "[contact][law]") {
  const ProfileLaw law = aar_law();
  // shifted left at rest (no creepage but the rolling-radius difference's): the net force on
  // the rails is toward the left (the rails push the wheelset back)
  wheelrail::WheelsetState w = state(0.1, 0.0);
  CHECK(wheelset_forces(law, w).net_force() > 0.0);
  for (double y : {-0.33, -0.2, -0.05, 0.0, 0.07, 0.25, 0.3, 0.33, 0.36}) {
    for (double psi : {-0.01, 0.0, 0.004}) {
      wheelrail::WheelsetState a = state(y, psi);
      a.y_dot = 1.5;
      a.psi_dot = -0.2;
      a.load_left = 30000.0;
      a.load_right = 36000.0;
      wheelrail::WheelsetState b = a;
      b.y = -a.y;
      b.psi = -a.psi;
      b.y_dot = -a.y_dot;
      b.psi_dot = -a.psi_dot;
      b.load_left = a.load_right;
      b.load_right = a.load_left;
      const wheelrail::WheelsetForces fa = wheelset_forces(law, a), fb = wheelset_forces(law, b);
      CHECK(fa.force_left == Approx(-fb.force_right).margin(1e-6));
      CHECK(fa.force_right == Approx(-fb.force_left).margin(1e-6));
      CHECK(fa.yaw_moment == Approx(-fb.yaw_moment).margin(1e-4));
      CHECK(fa.flange_left == Approx(fb.flange_right).margin(1e-6));
      CHECK(fa.overlap_left == Approx(fb.overlap_right).margin(1e-12));
      CHECK(fa.flanging == -fb.flanging);
    }
  }
}

namespace {
// The largest step of the wheels' lateral forces (and yaw moment / 30 in) over a sweep of y in
// steps of h: a jump shows as the same step at any h, a continuous law's steps shrink with h.
double worst_step(const ProfileLaw& law, double psi, double from, double to, double h) {
  double worst = 0.0;
  wheelrail::WheelsetForces prev = wheelset_forces(law, state(from, psi));
  for (double y = from + h; y < to; y += h) {
    const wheelrail::WheelsetForces f = wheelset_forces(law, state(y, psi));
    worst = std::max({worst, std::fabs(f.force_left - prev.force_left), std::fabs(f.force_right - prev.force_right),
                      std::fabs(f.yaw_moment - prev.yaw_moment) / 30.0});
    prev = f;
  }
  return worst;
}
}  // namespace

TEST_CASE("profile law: continuous in y on the treads, flange to flange", "[contact][law]") {
  // bound: the tread's gravitational stiffness and creep are far below 2e6 lb/in
  const ProfileLaw law = aar_law();
  const double end = law.table->flange_contact_y() - 0.002, h = 2e-5;
  for (double psi : {-0.008, 0.0, 0.008}) CHECK(worst_step(law, psi, -end, end, h) < 2e6 * h);
}

// Through the two-point band and the rail-compliance ramp: the law once stepped here by 100 to
// 1,300 lb (the table's axle-to-rail-level map jumped by 0.00023 in where the flange takes the
// contact, and the rail's give was solved on either side of that jump; law.cpp).
TEST_CASE("profile law: continuous in y through the flange contact", "[contact][law]") {
  const ProfileLaw law = aar_law();
  const double yf = law.table->flange_contact_y(), h = 2e-5;
  CHECK(worst_step(law, 0.0, yf - 0.002, yf + 0.03, h) < 2e6 * h);
  // and with the wheelset yawed either way (the flange's creep changes, not the geometry)
  for (double psi : {-0.008, 0.008}) CHECK(worst_step(law, psi, yf - 0.002, yf + 0.03, h) < 2e6 * h);
}

TEST_CASE("profile law: continuous in the wheel load through the flange contact", "[contact][law]") {
  // the left wheel's load swept from 5 to 60 kip in steps of 5 lb at shifts in the two-point
  // band (0.345 in), on the flange with the tread still loaded (0.36 in) and far up the flange
  // (0.40 in): a wheel's lateral force grows with its load at most by the flange's L/V, and
  // steepest (about 4 lb/lb) where the tread unloads; bound 10 lb/lb. The old law stepped by
  // 1,321 lb at 0.36 in and 29.4 kip.
  const ProfileLaw law = aar_law();
  const double h = 5.0;
  for (double y : {0.345, 0.36, 0.40}) {
    wheelrail::WheelsetState w = state(y, 0.0);
    w.load_left = 5000.0;
    wheelrail::WheelsetForces prev = wheelset_forces(law, w);
    double worst = 0.0;
    for (double v = 5000.0 + h; v < 60000.0; v += h) {
      w.load_left = v;
      const wheelrail::WheelsetForces f = wheelset_forces(law, w);
      worst = std::max({worst, std::fabs(f.force_left - prev.force_left), std::fabs(f.force_right - prev.force_right),
                        std::fabs(f.yaw_moment - prev.yaw_moment) / 30.0});
      prev = f;
    }
    INFO("y = " << y);
    CHECK(worst < 10.0 * h);
  }
}

TEST_CASE("profile law: a flanging wheel's L/V lies between Nadal's limit and tan(flange angle)", "[contact][law]") {
  // pushed past the flange contact with a large angle of attack, the left (flanging) wheel's
  // L/V approaches Nadal's (tan d - mu)/(1 + mu tan d) at its contact angle from below
  const ProfileLaw law = aar_law();
  wheelrail::WheelsetState w = state(0.45, 0.02);
  ContactDetail d;
  const wheelrail::WheelsetForces f = wheelset_forces(law, w, &d);
  REQUIRE(f.flanging == 1);
  const double delta = d.row_left.point[left][flange].angle, mu = law.params.friction;
  const double nadal = (std::tan(delta) - mu) / (1.0 + mu * std::tan(delta));
  // Nadal's is the smallest L/V at which the flange holds (friction at most mu up the flange),
  // tan(d) the largest (friction acting up the flange, as at a positive angle of attack); the
  // flange's longitudinal creep takes part of the friction, so the wheel sits between them
  const double lv = f.force_left / w.load_left;
  CHECK(lv >= nadal * 0.999);
  CHECK(lv <= std::tan(delta));
  CHECK(f.overlap_left > 0.0);
}

TEST_CASE("profile law parameters are checked", "[contact][law]") {
  ProfileLawParams p;
  CHECK_THROWS_WITH(make_profile_law(aar_on_136(), p), Catch::Matchers::Contains("nominal_semi_clearance_in"));
  p.nominal_semi_clearance_in = 0.3;
  p.friction = -1.0;
  CHECK_THROWS_WITH(make_profile_law(aar_on_136(), p), Catch::Matchers::Contains("profile_law.friction"));
  CHECK_THROWS_AS(make_profile_law(nullptr, ProfileLawParams{}), InputError);
}

TEST_CASE("profile law: the flanged rail gives way until its deflection balances the flange force", "[contact][law]") {
  // q = q0 - F_flange/K (law.cpp, solve_side): the contact row the law ends on is the rigid
  // table's at the axle shift q (its rail-level shift; past the flange's turning point a row's
  // own axle_y is not the axle's shift, docs/contact.md). The solve stops at |h| < 1e-10 in,
  // and the map's slope is at most about 20 there: 1e-8 in
  const ProfileLaw law = aar_law();
  const double yf = law.table->flange_contact_y(), k = law.params.rail_lateral_stiffness;
  int flanged = 0;
  for (double y = yf + 0.001; y < yf + 0.08; y += 0.0037)
    for (double psi : {-0.008, 0.0, 0.01}) {
      wheelrail::WheelsetState w = state(y, psi);
      w.y_dot = 0.7;
      ContactDetail d;
      const wheelrail::WheelsetForces f = wheelset_forces(law, w, &d);
      if (!(f.flange_left > 0.0)) continue;
      ++flanged;
      INFO("y = " << y << ", psi = " << psi << ", flange force " << f.flange_left);
      CHECK(d.row_left.y == Approx(law.table->rail_level_shift(y - f.flange_left / k)).margin(1e-8));
      // the right wheel is on its tread: its rail does not give, its row is the rigid one
      CHECK(d.row_right.y == Approx(law.table->rail_level_shift(y)).margin(1e-12));
    }
  CHECK(flanged > 40);
}

TEST_CASE("a shared contact table is the table of its inputs, built once", "[contact][geometry]") {
  const Profile wheel = load_profile(kProfiles + "/wheel-aar1b-new.csv", ProfileKind::wheel);
  const Profile rail = load_profile(kProfiles + "/rail-136re.csv", ProfileKind::rail);
  ContactSetup setup;
  setup.gauge_in = 56.75;
  const auto a = shared_contact_table(wheel, rail, setup);
  // the same inputs (profiles loaded again, an equal setup): the same table, not a new one
  const auto b = shared_contact_table(load_profile(kProfiles + "/wheel-aar1b-new.csv", ProfileKind::wheel),
                                      load_profile(kProfiles + "/rail-136re.csv", ProfileKind::rail), setup);
  CHECK(a == b);
  // and it is the table build_contact_table makes
  const ContactTable fresh = build_contact_table(wheel, rail, setup);
  REQUIRE(a->rows().size() == fresh.rows().size());
  for (std::size_t i = 0; i < fresh.rows().size(); i += 7) {
    CHECK(a->rows()[i].y == fresh.rows()[i].y);
    CHECK(a->rows()[i].roll == fresh.rows()[i].roll);
    CHECK(a->rows()[i].point[left][flange].gap == fresh.rows()[i].point[left][flange].gap);
  }
  CHECK(a->flange_contact_y() == fresh.flange_contact_y());
  // any other input: another table
  ContactSetup wider = setup;
  wider.gauge_in = 57.0;
  CHECK(shared_contact_table(wheel, rail, wider) != a);
  ContactSetup canted = setup;
  canted.rail_cant = 0.0;
  CHECK(shared_contact_table(wheel, rail, canted) != a);
  CHECK(shared_contact_table(load_profile(kProfiles + "/wheel-aar1b-worn.csv", ProfileKind::wheel), rail, setup) != a);
  // the same points smoothed otherwise are another fit, so another table
  SmoothingOptions rough;
  rough.window_in = 0.06;
  CHECK(shared_contact_table(load_profile(kProfiles + "/wheel-aar1b-new.csv", ProfileKind::wheel, rough), rail,
                             setup) != a);
}

TEST_CASE("the tread/flange split lands on the flange, not across a hollow worn tread", "[contact][geometry]") {
  // AAR-1B worn on 136RE: at 1:30 and 1:20 cant the contact first jumps across the hollow tread
  // (over an inch, landing at 7 deg) and only later onto the flange (at 75 deg); the split was put
  // at the larger jump, the tread's, and the "flange" slot then held the tread (flange contact at
  // 0.0006 in at 1:30, so a false flange climb). Flange contact comes at about 0.41 in at every cant.
  const Profile worn = load_profile(kProfiles + "/wheel-aar1b-worn.csv", ProfileKind::wheel);
  const Profile rail = load_profile(kProfiles + "/rail-136re.csv", ProfileKind::rail);
  for (double n : {20.0, 30.0, 40.0}) {
    INFO("cant 1:" << n);
    ContactSetup s;
    s.rail_cant = 1.0 / n;
    const ContactTable t = build_contact_table(worn, rail, s);
    CHECK(t.flange_contact_y() == Approx(0.41).margin(0.02));
    CHECK(t.wheel_split_y() < -0.9);  // in the throat, by the flange (the tread jump's middle lies at +0.37 in)
  }
}

TEST_CASE("contact tables of tight gauges, steep cants and flangeless wheels: built or refused by name",
          "[contact][geometry]") {
  const Profile wheel = load_profile(kProfiles + "/wheel-aar1b-new.csv", ProfileKind::wheel);
  const Profile worn = load_profile(kProfiles + "/wheel-aar1b-worn.csv", ProfileKind::wheel);
  const Profile rail = load_profile(kProfiles + "/rail-132re.csv", ProfileKind::rail);
  // a slot whose contact normal leans past 89 deg (the head's side, a slot that does not touch)
  // once stopped the whole table with a Hertz error (a negative curvature)
  ContactSetup s;
  s.rail_cant = 1.0 / 20.0;
  s.gauge_in = 56.0;
  CHECK_NOTHROW(build_contact_table(wheel, rail, s));
  s.gauge_in = 56.5;
  CHECK_NOTHROW(build_contact_table(worn, rail, s));
  // a reach wider than the rows can go (a track that widens): the table ends where the wheel
  // away from the flange runs its tread off the rail, not with an error
  s.gauge_in = 56.0;
  s.rail_cant = 1.0 / 40.0;
  s.y_max_in = 2.5;
  const ContactTable wide = build_contact_table(wheel, rail, s);
  CHECK(wide.rows().back().y < s.y_max_in + 0.03 * s.wheel_radius_in - 0.1);  // short of the reach asked
  CHECK(std::isfinite(wide.flange_contact_y()));
  // a gauge the wheelset does not fit: both flanges touch with it centred
  s.gauge_in = 55.0;
  CHECK_THROWS_WITH(build_contact_table(wheel, rail, s), Catch::Contains("does not fit the gauge"));
  // a wheel without a flange: a table, but no profile law (its overlap counts from the flange)
  std::vector<double> y, z;
  for (double v = -2.5; v <= 3.0 + 1e-9; v += 0.01) y.push_back(v), z.push_back(-0.05 * v);
  const ContactTable cone = build_contact_table(make_profile("flangeless", ProfileKind::wheel, y, z), rail);
  CHECK_FALSE(std::isfinite(cone.flange_contact_y()));
  ProfileLawParams p;
  p.nominal_semi_clearance_in = 0.325;
  CHECK_THROWS_WITH(make_profile_law(std::make_shared<const ContactTable>(cone), p),
                    Catch::Contains("flangeless") && Catch::Contains("does not touch"));
}

TEST_CASE("profile loader: a straight profile stepping back is out of order, not crossing itself far away",
          "[contact][profile]") {
  // collinear pieces of a straight line far apart once counted as crossing (an orientation of 0
  // taken for a change of side), and the message named the profile's first line
  std::string text = points_csv(-1.0, 1.0, 0.0, -0.05);
  text += "0.99,-0.0495\n";  // one step back along the same line, on the file's last line
  try {
    parse(text);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("y must increase strictly") != std::string::npos);
    CHECK(what.find("t.csv:2:") == std::string::npos);
  }
}

TEST_CASE("profile loader: a UTF-8 byte-order mark before the header is not part of it", "[contact][profile]") {
  CHECK(parse("\xEF\xBB\xBF" + points_csv(-1.0, 1.0, 0.0, -0.05)).node_y().size() > 3);
}

TEST_CASE("numbers read and written whatever the program's locale", "[contact][profile]") {
  // a program that sets a locale with a decimal comma (a Qt program does) once made the shipped
  // profiles unreadable and the contact CSV's numbers "1,5"
  struct Comma : std::numpunct<char> {
    char do_decimal_point() const override { return ','; }
  };
  const std::locale before = std::locale::global(std::locale(std::locale::classic(), new Comma));
  const char* c_before = std::setlocale(LC_NUMERIC, nullptr);
  const std::string saved = c_before ? c_before : "C";
  const bool comma_c = std::setlocale(LC_NUMERIC, "de_DE.UTF-8") != nullptr;  // where installed
  std::string csv, number;
  bool loaded = false;
  try {
    const ContactTable t = build_contact_table(shipped_profile(ShippedProfile::wheel_aar1b_new),
                                               shipped_profile(ShippedProfile::rail_132re));
    loaded = true;
    csv = contact_table_csv(t);
    number = detail::format_number(0.5);
  } catch (...) {
  }
  std::setlocale(LC_NUMERIC, saved.c_str());
  std::locale::global(before);
  INFO("C locale with a decimal comma: " << (comma_c ? "yes" : "not installed"));
  CHECK(loaded);
  CHECK(number == "0.5");
  std::istringstream lines(csv);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  CHECK(std::count(row.begin(), row.end(), ',') == std::count(header.begin(), header.end(), ','));
}
