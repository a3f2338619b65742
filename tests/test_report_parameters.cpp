// The car pinned to the report: every App. C.4 value as the report prints it, and the entries
// of the linear model against the App. C.3 listing of F, written in the C.4 symbols with the
// state numbering of App. C.5 (1-based: state 2k-1 is coordinate k, 2k its rate).
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <string>

#include "simcar/run/run.hpp"
#include "simcar/model/linear.hpp"
#include "simcar/params/vehicle.hpp"
#include "simcar/params/wheelrail.hpp"

using namespace simcar;

TEST_CASE("App. C.4: every parameter of the 100-ton hopper as the report prints it", "[params][report-table]") {
  // value as printed in C.4; where the OCR garbled a cell the reading is noted
  const std::map<std::string, double> c4{
      {"body_mass", 630.77},                          // M_C, lb sec^2/in (Ref. 7)
      {"body_twist_modal_inertia", 912000.0},         // M_XC (Note 1: 0.5 I_XC)
      {"body_vertical_bending_modal_mass", 317.2},    // M_YC (Note 1: 0.509 M_C)
      {"body_lateral_bending_modal_mass", 317.2},     // M_ZC
      {"bolster_mass", 3.78},                         // M_B (Ref. 35)
      {"sideframe_mass", 2.983},                      // M_S
      {"wheelset_mass", 7.731},                       // M_W
      {"body_roll_inertia", 1824000.0},               // I_XC, lb-in-sec^2 (Ref. 7)
      {"body_pitch_inertia", 16800000.0},             // I_YC
      {"body_yaw_inertia", 16657000.0},               // I_ZC
      {"bolster_roll_inertia", 2757.0},               // I_BX
      {"bolster_yaw_inertia", 2757.0},                // I_BZ
      {"sideframe_yaw_inertia", 1366.0},              // I_S
      {"wheelset_yaw_inertia", 5889.0},               // I_W
      {"lateral_stiffness", 20400.0},                 // K_Y, lb/in per truck
      {"lateral_stiffness_on_gib", 1020000.0},        // K_2Y
      {"vertical_stiffness", 44200.0},                // K_Z
      {"vertical_stiffness_solid", 2406000.0},        // K_2Z ("2,406.000.0": the comma read as a thousands separator)
      {"roll_contact_stiffness", 1.0e9},              // K_XXR = 10^9, printed "lb/in", read lb in/rad (a roll stiffness)
      {"tram_stiffness", 34300000.0},                 // K_ZT, lb-in/rad
      {"tram_stiffness_after_clearance", 343000000.0},// K_ZZNT = K_ZT x 10
      {"lateral_damping", 3242.0},                    // B_Y, lb-sec/in (Note 2)
      {"snubber_slope", 20000.0},                     // B_Z, nominal
      {"snubber_friction_up", 4000.0},                // FSNU = FSND = 4000.0 lb each side
      {"snubber_friction_down", 4000.0},
      {"centerplate_friction_moment", 56190.0},       // T_CP, lb in
      {"centerplate_free_rate", 1.745e-3},            // Delta_CP, rad/sec
      {"truck_semi_spacing", 243.0},                  // L_T
      {"cg_height_above_centerplate", 60.0},          // H_T
      {"half_wheelbase", 35.0},                       // a
      {"half_contact_distance", 29.75},               // b
      {"spring_group_semi_spacing", 39.52},           // W_SG
      {"bolster_height", 21.7},                       // h_SG
      {"gib_clearance", 0.375},                       // Delta_hg
      {"wheel_radius", 18.0},                         // R_o
      {"sidebearer_semi_spacing", 25.0},              // L_SB
      {"sidebearer_clearance", 0.25},                 // CL_SB
      {"centerplate_radius", 7.0},                    // R_CP
      {"spring_travel_to_solid", 0.91},               // COMSG
      {"spring_static_deflection", 2.78},             // EXT_SG
      {"twist_frequency", 44.08},                     // Omega_x
      {"vertical_bending_frequency", 108.45},         // Omega_y
      {"lateral_bending_frequency", 63.90},           // Omega_z
      {"twist_mode_at_truck", 0.9274},                // Gamma_x
      {"vertical_bending_mode_at_truck", 0.6237},     // Gamma_y
      {"lateral_bending_mode_at_truck", 0.6237},      // Gamma_z
      {"lateral_bending_slope_at_truck", 0.01028},    // Gamma'_z, 1/in
      {"tram_clearance_angle", 0.05236},              // Psi_NT
  };
  VehicleParams p;
  int compared = 0;
  visit_fields(p, [&](const char* name, double& value, const char*, double, double) {
    if (std::string(name) == "gravity") return;  // not in C.4 (standard gravity, core/units.hpp)
    INFO(name);
    REQUIRE(c4.count(name) == 1);
    CHECK(value == c4.at(name));
    ++compared;
  });
  CHECK(compared == static_cast<int>(c4.size()));
  // wheel/rail (C.4 "Rail Wheel Parameters", §3.3)
  const WheelRailParams w;
  CHECK(w.cone_angle == 0.05);
  CHECK(w.longitudinal_creep_coefficient == 1.96e6);
  CHECK(w.lateral_creep_coefficient == 1.83e6);
  CHECK(w.friction == 0.375);
  CHECK(w.flange_angle_deg == 67.0);
  CHECK(w.flange_lead_stiffness == 1.0e6);  // §3.3.1, Fig. 3.3-1
}

TEST_CASE("App. C.4: the derived values against hand values", "[params][report-table]") {
  const VehicleParams p;
  const DerivedVehicle d = derive(p);
  const double g = 9.80665 / 0.0254;                          // 386.0886 in/s^2
  CHECK(d.body_weight == Approx(630.77 * g).epsilon(1e-12));  // W_C = 243,533 lb
  CHECK(d.body_weight == Approx(243533.1).epsilon(1e-6));  // 630.77 x 386.0886
  CHECK(d.static_wheel_load == Approx((630.77 + 2.0 * (3.78 + 2 * 2.983 + 2 * 7.731)) * g / 8.0).epsilon(1e-12));
  CHECK(d.static_wheel_load == Approx(32868.0).epsilon(3e-4));                         // §3.4.3: 32,868 lb
  CHECK(d.roll_moment_centerplate == Approx(0.5 * 243533.1 * 7.0).epsilon(1e-6));  // MOM_1 = 852,366 lb in
  CHECK(d.roll_moment_sidebearer == Approx(0.5 * 243533.1 * 25.0).epsilon(1e-6));  // MOM_2 = 3,044,164 lb in
  CHECK(d.roll_angle_centerplate == Approx(8.52e-4).epsilon(5e-4));                   // Phi_1 (C.4)
  CHECK(d.roll_angle_sidebearer == Approx(3.04e-3).epsilon(2e-3));                    // Phi_2
  CHECK(d.roll_angle_clearance == Approx(0.25 / 18.0).epsilon(1e-12));                // Phi_3 = 0.0139
}

namespace {
// the listing's F(i, j), 1-based
struct Listing {
  const model::Linearization& lin;
  double operator()(int i, int j) const { return lin.F(i - 1, j - 1); }
};
}  // namespace

TEST_CASE("App. C.3: the linear model's F against the listing, entry by entry", "[linear][report-table]") {
  simcar::Scenario s = simcar::load_scenario("", {"track.curve_deg=0", "speed_mph=15"});
  const simcar::Prepared prep(s);
  const model::Model& m = prep.model;
  const model::Linearization lin = model::linearize(m);
  const Listing F{lin};
  const VehicleParams& p = s.vehicle;
  const WheelRailParams w = prep.wheel_rail;
  // the C.2 symbols
  const double MCINV = 1.0 / p.body_mass, IXCINV = 1.0 / p.body_roll_inertia, IYCINV = 1.0 / p.body_pitch_inertia,
               IZCINV = 1.0 / p.body_yaw_inertia, MXCINV = 1.0 / p.body_twist_modal_inertia,
               MYCINV = 1.0 / p.body_vertical_bending_modal_mass;
  const double MTINV = 1.0 / (2 * p.sideframe_mass + 2 * p.wheelset_mass);
  const double IWINV = 1.0 / (p.bolster_yaw_inertia + 2 * p.spring_group_semi_spacing * p.spring_group_semi_spacing *
                                                          p.sideframe_mass +
                              2 * p.wheelset_yaw_inertia);
  const double ISINV = 1.0 / (2 * p.sideframe_yaw_inertia + 2 * p.half_wheelbase * p.half_wheelbase * p.wheelset_mass);
  const double IBINV = 1.0 / p.bolster_roll_inertia;
  const double KY = p.lateral_stiffness, BY = p.lateral_damping, KZ = p.vertical_stiffness, BZ = p.snubber_slope;
  const double HT = p.cg_height_above_centerplate, LT = p.truck_semi_spacing, A = p.half_wheelbase,
               B = p.half_contact_distance, WSG = p.spring_group_semi_spacing;
  const double KXXR = p.roll_contact_stiffness, KXXG = 0.5 * derive(p).body_weight * HT;  // KXXG: W_C H_T / 2 per truck
  const double KZT = p.tram_stiffness, GAMSX = p.twist_mode_at_truck, GAMSY = p.vertical_bending_mode_at_truck,
               GAMSZ = p.lateral_bending_mode_at_truck;
  const double F11 = w.longitudinal_creep_coefficient, F22 = w.lateral_creep_coefficient, ALPHA = w.cone_angle,
               R0 = p.wheel_radius, VIPS = prep.speed;
  // simcar's split of the centreplate friction into F: its slope T_CP / D_CP (the listing's BZZ);
  // the listing's KZZ (body/bolster yaw stiffness) is 0 (C.4: other linear coefficients 0)
  const double BZZ = p.centerplate_friction_moment / p.centerplate_free_rate, KZZ = 0.0;
  // bolster roll on the two spring groups of a truck (the listing's KXX, BXX)
  const double KXX = KZ * WSG * WSG, BXX = BZ * WSG * WSG;
  const auto rel = [](double v) { return Approx(v).epsilon(1e-12).margin(1e-9); };
  int compared = 0;
  const auto check = [&](int i, int j, double listing) {
    INFO("F(" << i << "," << j << ")");
    CHECK(F(i, j) == rel(listing));
    ++compared;
  };
  // body lateral (row 2)
  check(2, 1, -MCINV * (KY + KY));
  check(2, 2, -MCINV * (BY + BY));
  check(2, 5, -MCINV * (KY + KY) * HT);
  check(2, 6, -MCINV * (BY + BY) * HT);
  check(2, 15, -MCINV * (KY + KY) * GAMSZ);
  check(2, 16, -MCINV * (BY + BY) * GAMSZ);
  check(2, 17, KY * MCINV);
  check(2, 18, BY * MCINV);
  check(2, 23, KY * MCINV);
  check(2, 24, BY * MCINV);
  // body bounce (row 4)
  check(4, 3, -MCINV * (KZ + KZ));
  check(4, 4, -MCINV * (BZ + BZ));
  check(4, 13, -MCINV * (KZ + KZ) * GAMSY);
  check(4, 14, -MCINV * (BZ + BZ) * GAMSY);
  // body roll (row 6; the listing scales this row by HXCINV, read here as IXCINV = 1/I_XC, the
  // library's default reading "cg": see Readings::body_roll_inertia)
  check(6, 1, -IXCINV * (KY + KY) * HT);
  check(6, 2, -IXCINV * (BY + BY) * HT);
  check(6, 5, -IXCINV * (2.0 * (KXXR - KXXG) + (KY + KY) * HT * HT));
  check(6, 6, -IXCINV * (BY + BY) * HT * HT);  // - 2 IXCINV BXXR, BXXR = 0
  check(6, 15, -IXCINV * (KY + KY) * GAMSZ * HT);
  check(6, 16, -IXCINV * (BY + BY) * GAMSZ * HT);
  check(6, 17, IXCINV * KY * HT);
  check(6, 18, IXCINV * BY * HT);
  check(6, 23, IXCINV * KY * HT);
  check(6, 24, IXCINV * BY * HT);
  check(6, 29, IXCINV * KXXR);
  check(6, 31, IXCINV * KXXR);
  // body pitch, yaw (rows 8, 10)
  check(8, 7, -IYCINV * (KZ + KZ) * LT * LT);
  check(8, 8, -IYCINV * (BZ + BZ) * LT * LT);
  check(10, 9, -IZCINV * (KZZ + KZZ + (KY + KY) * LT * LT));
  check(10, 10, -IZCINV * (BZZ + BZZ + (BY + BY) * LT * LT));
  check(10, 17, IZCINV * KY * LT);
  check(10, 18, IZCINV * BY * LT);
  check(10, 20, IZCINV * BZZ);
  check(10, 23, -IZCINV * KY * LT);
  check(10, 24, -IZCINV * BY * LT);
  check(10, 26, IZCINV * BZZ);
  // twist (row 12), vertical bending (row 14)
  check(12, 11, -MXCINV * ((2.0 * (KXXR - KXXG) + (KY + KY) * HT * HT) * GAMSX * GAMSX +
                           p.body_twist_modal_inertia * p.twist_frequency * p.twist_frequency));
  check(12, 12, -MXCINV * (BY + BY) * HT * HT * GAMSX * GAMSX);
  check(12, 17, KY * MXCINV * GAMSX * HT);
  check(12, 18, BY * MXCINV * GAMSX * HT);
  check(12, 23, -KY * MXCINV * GAMSX * HT);
  check(12, 24, -BY * MXCINV * GAMSX * HT);
  check(12, 29, MXCINV * KXXR * GAMSX);
  check(12, 31, -MXCINV * KXXR * GAMSX);
  check(14, 3, -MYCINV * (KZ + KZ) * GAMSY);
  check(14, 4, -MYCINV * (BZ + BZ) * GAMSY);
  check(14, 13, -MYCINV * ((KZ + KZ) * GAMSY * GAMSY + p.body_vertical_bending_modal_mass *
                                                           p.vertical_bending_frequency * p.vertical_bending_frequency));
  check(14, 14, -MYCINV * (BZ + BZ) * GAMSY * GAMSY);
  // truck A lateral (row 18), wheelset yaw (row 20), sideframe yaw (row 22)
  check(18, 1, KY * MTINV);
  check(18, 2, BY * MTINV);
  check(18, 5, KY * HT * MTINV);
  check(18, 6, BY * HT * MTINV);
  check(18, 9, KY * LT * MTINV);
  check(18, 10, BY * LT * MTINV);
  check(18, 11, KY * GAMSX * HT * MTINV);
  check(18, 12, BY * GAMSX * HT * MTINV);
  check(18, 15, KY * GAMSZ * MTINV);
  check(18, 16, BY * GAMSZ * MTINV);
  check(18, 17, -KY * MTINV);
  check(18, 18, -(BY + F22 * 4.0 / VIPS) * MTINV);
  check(18, 19, F22 * MTINV * 4.0);
  check(20, 9, KZZ * IWINV);
  check(20, 10, BZZ * IWINV);
  check(20, 17, -B * F11 * ALPHA / R0 * IWINV * 4.0);
  check(20, 19, -(KZT + KZZ) * IWINV);
  check(20, 21, KZT * IWINV);
  check(22, 19, KZT * ISINV);
  check(22, 21, -KZT * ISINV);
  check(22, 22, -(F22 * A * A * 4.0 / VIPS) * ISINV);  // - BZT ISINV, BZT = 0
  // truck B (rows 24, 26, 28): the lever terms change sign
  check(24, 9, -KY * LT * MTINV);
  check(24, 11, -KY * GAMSX * HT * MTINV);
  check(24, 23, -KY * MTINV);
  check(24, 24, -(BY + F22 * 4.0 / VIPS) * MTINV);
  check(24, 25, F22 * MTINV * 4.0);
  check(26, 23, -B * F11 * ALPHA / R0 * IWINV * 4.0);
  check(26, 25, -(KZT + KZZ) * IWINV);
  check(28, 27, -KZT * ISINV);
  check(28, 28, -(F22 * A * A * 4.0 / VIPS) * ISINV);
  // bolster roll (rows 30, 32)
  check(30, 5, IBINV * KXXR);
  check(30, 11, IBINV * KXXR * GAMSX);
  check(30, 29, -IBINV * (KXX + KXXR));
  check(30, 30, -IBINV * BXX);
  check(32, 5, IBINV * KXXR);
  check(32, 11, -IBINV * KXXR * GAMSX);
  check(32, 31, -IBINV * (KXX + KXXR));
  check(32, 32, -IBINV * BXX);
  CHECK(compared == 86);
  // entries the listing does not print legibly, against App. B.2 term by term: the wheelset
  // yaw's own creep damping, 2 axles x 2B^2 F11 / v (§3.3.2), plus the centreplate's slope
  CHECK(F(20, 20) == rel(-(4.0 * B * B * F11 / VIPS + BZZ) * IWINV));
  CHECK(F(26, 26) == rel(-(4.0 * B * B * F11 / VIPS + BZZ) * IWINV));
}

TEST_CASE("App. B.2.6: the wheel loads from equalization and the truck's roll balance, by hand", "[vehicle][report-table]") {
  // body displaced 0.1 in to the left on tangent track, nothing else: the lateral suspension
  // carries F_yA = K_Y 0.1 in = 2,040 lb (inside the gib clearance), the spring groups nothing.
  // H_SG F_yA - H_SG F_GA + W_SG F_zRA - W_SG F_zLA = 2B F_zAL - 2B F_zAR gives the difference
  // of the truck's left and right wheel loads, H_SG F_yA / 2B, with the sum unchanged.
  const simcar::Prepared prep(simcar::load_scenario("", {"track.curve_deg=0"}));
  const model::Model& m = prep.model;
  model::State x = model::State::Zero();
  x[2 * model::body_lateral] = 0.1;
  model::Data d;
  model::evaluate(m, x, model::InputVector::Zero(), d);
  const VehicleParams& p = m.vehicle;
  const double fy = p.lateral_stiffness * 0.1;
  CHECK(d.truck_lateral_force[0] == Approx(fy).epsilon(1e-12));
  const double diff = p.bolster_height * fy / (2.0 * p.half_contact_distance);  // 744 lb
  for (int t = 0; t < 2; ++t) {
    INFO("truck " << t);
    CHECK(d.load_left[t] - d.load_right[t] == Approx(diff).epsilon(1e-12));
    CHECK(d.load_left[t] + d.load_right[t] == Approx(2.0 * m.derived.static_wheel_load).epsilon(1e-12));
  }
  CHECK(diff == Approx(744.0).epsilon(1e-3));
}
