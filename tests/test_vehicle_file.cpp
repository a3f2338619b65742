// Tests of the vehicle files (params/vehicle_file.hpp): the loaded hopper's file is App. C.4
// exactly, the empty car's every value is its documented derivation (docs/criteria.md), the
// natural frequencies of both by hand formula, and the loader's strictness.
#include <catch2/catch.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "simcar/params/vehicle_file.hpp"
#include "simcar/params/wheelrail.hpp"

using namespace simcar;

namespace {

const std::string kDir = std::string(SIMCAR_SOURCE_DIR) + "/examples/vehicles/";

// the file's numbers are rounded to 5 significant digits: at most 5e-5 of the value
Approx rounded(double exact) { return Approx(exact).epsilon(5e-5); }

// Hand formulas of docs/criteria.md, Hz.
// Bounce: the body on the spring groups of both trucks, omega^2 = 2 K_Z / M_C.
double bounce_hz(const VehicleParams& p) {
  return std::sqrt(2.0 * p.vertical_stiffness / p.body_mass) / (2.0 * units::pi);
}

// Lateral/roll of the body: coordinates y (CG lateral) and phi (roll); the lateral springs
// 2 K_Y act H_T below the CG, on y - H_T phi; the spring groups give 2 K_Z W_SG^2 in roll, and
// gravity takes off W_C H_T. det(K - w^2 M) = 0 with M = diag(M_C, I_XC):
//   M I w^4 - (k_y I + K22 M) w^2 + (k_y K22 - (k_y H)^2) = 0,
//   k_y = 2 K_Y, K22 = k_y H^2 + 2 K_Z W_SG^2 - W_C H.
struct Sway {
  double lower_hz, upper_hz;
};
Sway sway(const VehicleParams& p) {
  const double m = p.body_mass, i = p.body_roll_inertia, h = p.cg_height_above_centerplate;
  const double ky = 2.0 * p.lateral_stiffness;
  const double k22 = ky * h * h +
                     2.0 * p.vertical_stiffness * p.spring_group_semi_spacing * p.spring_group_semi_spacing -
                     m * p.gravity * h;
  const double a = m * i, b = -(ky * i + k22 * m), c = ky * k22 - (ky * h) * (ky * h);
  const double d = std::sqrt(b * b - 4.0 * a * c);
  return {std::sqrt((-b - d) / (2.0 * a)) / (2.0 * units::pi), std::sqrt((-b + d) / (2.0 * a)) / (2.0 * units::pi)};
}

std::string with(const std::string& key, const nlohmann::json& value) {
  auto doc = nlohmann::json::parse(vehicle_to_json(VehicleParams{}));
  doc[key] = value;
  return doc.dump();
}

}  // namespace

TEST_CASE("the loaded hopper's vehicle file is App. C.4 exactly", "[vehicle_file]") {
  VehicleParams file = load_vehicle_file(kDir + "hopper-100t-loaded.json");
  VehicleParams defaults;
  int n = 0;
  visit_fields(file, [&](const char* name, double& v, const char*, double, double) {
    visit_fields(defaults, [&](const char* m, double& d, const char*, double, double) {
      if (std::string(m) == name) {
        INFO(name);
        CHECK(v == d);
        ++n;
      }
    });
  });
  CHECK(n == 49);
  // and it is what vehicle_to_json writes of the defaults
  CHECK(parse_vehicle(vehicle_to_json(defaults), "text").body_mass == defaults.body_mass);
}

TEST_CASE("the empty hopper: every value is its documented derivation", "[vehicle_file]") {
  const VehicleParams L = load_vehicle_file(kDir + "hopper-100t-loaded.json");
  const VehicleParams E = load_vehicle_file(kDir + "hopper-100t-empty.json");
  const DerivedVehicle dl = derive(L), de = derive(E);
  const double g = L.gravity;
  // light weight 63,000 lb = 263,000 lb gross rail load less the 100 tons (200,000 lb) of
  // lading; the trucks are the same, so the body is 63,000 lb less two trucks
  const double body_weight = 63000.0 - 2.0 * dl.truck_weight;
  CHECK(body_weight == Approx(43534.958).epsilon(1e-7));
  CHECK(E.body_mass == rounded(body_weight / g));
  CHECK(de.body_weight + 2.0 * de.truck_weight == rounded(63000.0));
  CHECK(de.static_wheel_load == rounded(7875.0));
  const double r = body_weight / dl.body_weight;  // 0.17876
  // roll inertia: a thin-walled shell 120 in square, k^2 = a^2/3
  CHECK(E.body_roll_inertia == rounded(E.body_mass * 120.0 * 120.0 / 3.0));
  // pitch: a uniform body over 2 l_c, l_c = L_T / 0.756 (C.4 note 1); yaw keeps C.4's I_ZC/I_YC
  const double length = 2.0 * 243.0 / 0.756;
  CHECK(E.body_pitch_inertia == rounded(E.body_mass * length * length / 12.0));
  CHECK(E.body_yaw_inertia == rounded(E.body_mass * length * length / 12.0 * 16657000.0 / 16800000.0));
  // the modal masses keep C.4's ratios (0.5 I_XC; 317.2/630.77 M_C)
  CHECK(E.body_twist_modal_inertia == rounded(0.5 * E.body_mass * 4800.0));
  CHECK(E.body_vertical_bending_modal_mass == rounded(E.body_mass * 317.2 / 630.77));
  CHECK(E.body_lateral_bending_modal_mass == rounded(E.body_mass * 317.2 / 630.77));
  // the same structure with less mass: Omega scales as sqrt(modal mass ratio)
  CHECK(E.twist_frequency == rounded(44.08 * std::sqrt(912000.0 / (0.5 * body_weight / g * 4800.0))));
  CHECK(E.vertical_bending_frequency == rounded(108.45 / std::sqrt(r)));
  CHECK(E.lateral_bending_frequency == rounded(63.90 / std::sqrt(r)));
  CHECK(E.twist_mode_at_truck == L.twist_mode_at_truck);
  // CG: the empty shell's 45 in above the centre plate (loaded 60 in)
  CHECK(E.cg_height_above_centerplate == 45.0);
  // same springs: the static deflection scales with the sprung load (half the body and the
  // bolster per truck); the solid height does not move, so the travel to solid grows
  const double wb = L.bolster_mass * g;
  const double q = (0.5 * body_weight + wb) / (0.5 * dl.body_weight + wb);
  CHECK(q == Approx(0.18849).epsilon(1e-4));
  CHECK(E.spring_static_deflection == rounded(2.78 * q));
  CHECK(E.spring_travel_to_solid == rounded(0.91 + 2.78 - 2.78 * q));
  CHECK(E.spring_static_deflection + E.spring_travel_to_solid == Approx(3.69));
  // centre plate friction moment follows the centre plate load (Coulomb friction)
  CHECK(E.centerplate_friction_moment == rounded(56190.0 * r));
  // unchanged: the trucks, snubbers (constant column friction), dimensions
  CHECK(E.snubber_friction_up == 4000.0);
  CHECK(E.snubber_friction_down == 4000.0);
  CHECK(E.lateral_stiffness == L.lateral_stiffness);
  CHECK(E.vertical_stiffness == L.vertical_stiffness);
  CHECK(E.lateral_damping == L.lateral_damping);
  CHECK(E.wheelset_mass == L.wheelset_mass);
  CHECK(E.truck_semi_spacing == L.truck_semi_spacing);
  int changed = 0;
  VehicleParams e = E, l = L;
  visit_fields(e, [&](const char* name, double& v, const char*, double, double) {
    visit_fields(l, [&](const char* m, double& x, const char*, double, double) {
      if (std::string(m) == name && v != x) ++changed;
    });
  });
  CHECK(changed == 14);  // the fourteen of docs/criteria.md's table
}

TEST_CASE("the empty car's natural frequencies by hand formula", "[vehicle_file]") {
  const VehicleParams L = load_vehicle_file(kDir + "hopper-100t-loaded.json");
  const VehicleParams E = load_vehicle_file(kDir + "hopper-100t-empty.json");
  // the loaded car, by hand: lower sway (rock and roll) 0.7643 Hz, upper sway 2.1928 Hz,
  // bounce 1.8841 Hz
  CHECK(sway(L).lower_hz == Approx(0.76431).epsilon(1e-4));
  CHECK(sway(L).upper_hz == Approx(2.19282).epsilon(1e-4));
  CHECK(bounce_hz(L) == Approx(1.88413).epsilon(1e-4));
  // the empty car: 1.9297, 3.9595, 4.4562 Hz
  CHECK(sway(E).lower_hz == Approx(1.92971).epsilon(1e-4));
  CHECK(sway(E).upper_hz == Approx(3.95955).epsilon(1e-4));
  CHECK(bounce_hz(E) == Approx(4.45624).epsilon(1e-4));
  // §2.2.4: "the light car natural frequencies are higher than those for a laden car by a
  // factor approaching 2". Band 1.6-2.4 for bounce and upper sway:
  const double bounce_ratio = bounce_hz(E) / bounce_hz(L), upper_ratio = sway(E).upper_hz / sway(L).upper_hz;
  CHECK(bounce_ratio == Approx(2.3651).epsilon(1e-4));  // sqrt(M_C / M_C,empty): same springs
  CHECK(bounce_ratio > 1.6);
  CHECK(bounce_ratio < 2.4);
  CHECK(upper_ratio == Approx(1.8057).epsilon(1e-4));
  CHECK(upper_ratio > 1.6);
  CHECK(upper_ratio < 2.4);
  // The lower sway (roll) ratio is 2.52, above the band: gravity's W_C H_T takes 10.6 % of the
  // loaded car's roll stiffness and 1.4 % of the empty car's, so the loaded roll frequency is
  // depressed more than the mass ratio alone would give (docs/criteria.md).
  CHECK(sway(E).lower_hz / sway(L).lower_hz == Approx(2.5248).epsilon(1e-4));
}

TEST_CASE("the creep coefficients of the empty car follow R^(2/3)", "[vehicle_file]") {
  const WheelRailParams w;
  const WheelRailParams e = creep_coefficients_at(w, 32874.77, 7875.05);
  CHECK(e.lateral_creep_coefficient == Approx(1.83e6 * 0.385710).epsilon(1e-5));
  CHECK(e.longitudinal_creep_coefficient == Approx(1.96e6 * 0.385710).epsilon(1e-5));
  CHECK(e.friction == w.friction);
  CHECK_THROWS_AS(creep_coefficients_at(w, 0.0, 1.0), InputError);
}

TEST_CASE("the vehicle-file loader is strict", "[vehicle_file]") {
  const auto fails_with = [](const std::string& text, const std::string& a, const std::string& b) {
    try {
      parse_vehicle(text, "car.json");
      FAIL("expected an InputError");
    } catch (const InputError& e) {
      const std::string what = e.what();
      INFO(what);
      CHECK(what.find(a) != std::string::npos);
      CHECK(what.find(b) != std::string::npos);
      CHECK(what.find("car.json") != std::string::npos);
    }
  };
  auto missing = nlohmann::json::parse(vehicle_to_json(VehicleParams{}));
  missing.erase("gib_clearance");
  fails_with(missing.dump(), "gib_clearance", "missing: a vehicle file must give every field");
  fails_with(with("gib_clearanse", 0.375), "gib_clearanse", "unknown key");
  fails_with(with("body_mass", "heavy"), "body_mass", "expected a number, got \"heavy\"");
  fails_with(with("body_mass", true), "body_mass", "expected a number, got true");
  fails_with(with("body_mass", -5.0), "body_mass: value -5 lb s^2/in", "allowed range [0.001, 1e+12]");
  fails_with(with("centerplate_radius", 60.0), "centerplate_radius", "allowed range [0.1, 50] in");
  fails_with(with("sidebearer_semi_spacing", 6.0), "vehicle.sidebearer_semi_spacing", "must exceed centerplate_radius");
  fails_with("[1, 2]", "(document)", "expected an object");
  fails_with("{\"body_mass\": 1e999}", "car.json", "malformed JSON");
  fails_with("{\"body_mass\": ", "car.json", "malformed JSON");
  // the strict reader of every input file: a key given twice, nesting without end
  fails_with(with("body_mass", 5.0).substr(0, with("body_mass", 5.0).rfind('}')) + ", \"body_mass\": 100}", "body_mass",
             "duplicate key");
  fails_with(std::string(100000, '[') + std::string(100000, ']'), "car.json", "nested deeper than 64");
  CHECK_THROWS_WITH(load_vehicle_file(kDir + "no-such-car.json"), Catch::Contains("cannot open the vehicle file"));
  // a whole number is a number
  CHECK(parse_vehicle(with("wheel_radius", 18), "car.json").wheel_radius == 18.0);
}
