// Tests of the modal analysis (model/modes.hpp) against hand-computed frequencies.
#include <catch2/catch.hpp>

#include <cmath>

#include "simcar/core/units.hpp"
#include "simcar/run/run.hpp"
#include "simcar/model/modes.hpp"

using namespace simcar;

namespace {
const model::Mode* find_mode(const std::vector<model::Mode>& ms, int coordinate, double min_share) {
  for (const auto& m : ms)
    if (!m.dominant.empty() && m.dominant.front().coordinate == coordinate && m.dominant.front().share >= min_share)
      return &m;
  return nullptr;
}
}  // namespace

TEST_CASE("modes: body pitch on the spring groups, friction slipping, is the hand-computed undamped mode",
          "[modes]") {
  // App. B.2 pitch: I_YC theta'' = -(K_Z + K_Z) L_T^2 theta (App. C.3 F(8,7)); with the snubbers
  // slipping (zero slope) nothing damps it: f = sqrt(2 K_Z L_T^2 / I_YC) / 2 pi = 2.806 Hz
  simcar::Scenario s = simcar::load_scenario("", {"track.curve_deg=0"});
  const simcar::Prepared p(s);
  const VehicleParams& vp = s.vehicle;
  const double expected = std::sqrt(2.0 * vp.vertical_stiffness * vp.truck_semi_spacing * vp.truck_semi_spacing /
                                    vp.body_pitch_inertia) /
                          (2.0 * units::pi);
  for (bool massless : {true, false}) {
    model::ModalOptions o;
    o.friction_slipping = true;
    o.massless_trucks = massless;
    const auto ms = model::modes(p.model, o);
    const model::Mode* pitch = find_mode(ms, model::body_pitch, 0.99);
    INFO("massless trucks " << massless);
    REQUIRE(pitch != nullptr);
    CHECK(pitch->frequency_hz == Approx(expected).epsilon(1e-9));
    CHECK(pitch->damping_ratio == Approx(0.0).margin(1e-9));
  }
  CHECK(expected == Approx(2.806).epsilon(1e-3));
  // with the snubbers at their small-motion slope (B_Z) the pitch is overdamped: zeta = B_Z L_T^2 /
  // sqrt(2 K_Z L_T^2 I_YC) = 3.99, so no oscillatory pitch mode remains
  model::ModalOptions o;
  const auto damped = model::modes(p.model, o);
  for (const auto& m : damped)
    if (!m.dominant.empty() && m.dominant.front().coordinate == model::body_pitch) CHECK(m.frequency_hz == 0.0);
}

TEST_CASE("modes: the lower sway/roll mode against the two-degree-of-freedom hand model", "[modes]") {
  // Hand model (lateral y and roll phi of the body on rigid trucks, App. B.2/B.3): stiffness
  // [[2 K_Y, 2 K_Y H_T], [2 K_Y H_T, 2 K_Y H_T^2 + 2 K_Z W_SG^2 - W_C H_T]] and masses
  // diag(M_C, I_XC): the lower root. The car's trucks follow the rails through the creep
  // forces, not rigidly, so the full model comes out a little higher: within 3 %.
  for (const char* reading : {"cg", "centerplate"}) {
    simcar::Scenario s = simcar::load_scenario("", {"track.curve_deg=0", "speed_mph=18",
                                            std::string("readings.body_roll_inertia=") + reading});
    const simcar::Prepared p(s);
    const VehicleParams& vp = p.model.vehicle;  // with the reading applied
    const double ky = 2.0 * vp.lateral_stiffness, h = vp.cg_height_above_centerplate;
    const double k11 = ky, k12 = ky * h,
                 k22 = ky * h * h + 2.0 * vp.vertical_stiffness * vp.spring_group_semi_spacing *
                                        vp.spring_group_semi_spacing -
                       p.model.derived.body_weight * h;
    const double m1 = vp.body_mass, m2 = vp.body_roll_inertia;
    // det(K - w^2 M) = 0: m1 m2 a^2 - (k11 m2 + k22 m1) a + (k11 k22 - k12^2) = 0, a = w^2
    const double qa = m1 * m2, qb = -(k11 * m2 + k22 * m1), qc = k11 * k22 - k12 * k12;
    const double a = (-qb - std::sqrt(qb * qb - 4.0 * qa * qc)) / (2.0 * qa);
    const double hand = std::sqrt(a) / (2.0 * units::pi);
    model::ModalOptions o;
    o.friction_slipping = true;
    const auto ms = model::modes(p.model, o);
    const model::Mode* sway = nullptr;
    for (const auto& m : ms) {
      bool roll = false;
      for (const auto& d : m.dominant) roll = roll || (d.coordinate == model::body_roll && d.share > 0.1);
      if (m.frequency_hz > 0.3 && roll) {
        sway = &m;
        break;
      }
    }
    INFO("reading " << reading << ": hand model " << hand << " Hz");
    REQUIRE(sway != nullptr);
    CHECK(sway->frequency_hz == Approx(hand).epsilon(0.03));
    CHECK(sway->damping_ratio > 0.0);
    CHECK(sway->damping_ratio < 0.2);
  }
}
