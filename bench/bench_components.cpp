// Cost of each component: the wheel/rail law per wheelset, each suspension element, and the
// track inputs of one car position. Inputs sweep every branch (tread, flange ramp, flange
// saturated; each element's segments), cycled so the branch predictor sees a real mix.
#include <benchmark/benchmark.h>

#include <array>
#include <charconv>
#include <memory>
#include <vector>

#include "simcar/contact/law.hpp"
#include "simcar/io/number.hpp"
#include "simcar/simcar.hpp"

namespace {

using namespace simcar;

constexpr int kPoints = 64;

std::array<wheelrail::WheelsetState, kPoints> wheelset_states(const wheelrail::Law& law) {
  std::array<wheelrail::WheelsetState, kPoints> s{};
  for (int i = 0; i < kPoints; ++i) {
    auto& w = s[i];
    w.y = -0.8 + 1.6 * i / (kPoints - 1);  // both flanges, the tread between
    w.psi = units::deg_to_rad(0.6) * ((i % 3) - 1);
    w.y_dot = 0.5 * ((i % 5) - 2);
    w.psi_dot = -units::curvature_per_in(10.0) * 264.0;
    w.speed = 264.0;
    w.load_left = law.v_static * (1.0 + 0.2 * ((i % 7) - 3) / 3.0);
    w.load_right = 2.0 * law.v_static - w.load_left;
    w.semi_clearance = 0.325;
  }
  return s;
}

void BM_WheelsetForces(benchmark::State& state) {
  const auto law = wheelrail::make_law(VehicleParams{}, WheelRailParams{});
  const auto states = wheelset_states(law);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wheelrail::wheelset_forces(law, states[i]));
    i = (i + 1) % kPoints;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WheelsetForces);

// The profile law (contact/law.hpp) on the same states: AAR-1B-like wheel on 136RE-like rail,
// cubic saturation (the default) and FASTSIM 10 x 10.
void BM_ProfileLaw(benchmark::State& state, contact::Saturation saturation) {
  const auto law0 = wheelrail::make_law(VehicleParams{}, WheelRailParams{});
  const auto states = wheelset_states(law0);
  const auto table = std::make_shared<const contact::ContactTable>(contact::build_contact_table(
      contact::load_profile(SIMCAR_PROFILE_DIR "/wheel-aar1b-new.csv", contact::ProfileKind::wheel),
      contact::load_profile(SIMCAR_PROFILE_DIR "/rail-136re.csv", contact::ProfileKind::rail)));
  contact::ProfileLawParams p;
  p.nominal_semi_clearance_in = 0.325;
  p.saturation = saturation;
  const auto law = contact::make_profile_law(table, p);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(contact::wheelset_forces(law, states[i]));
    i = (i + 1) % kPoints;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(BM_ProfileLaw, cubic, contact::Saturation::cubic);
BENCHMARK_CAPTURE(BM_ProfileLaw, fastsim, contact::Saturation::fastsim);

template <Eval (*Element)(const suspension::Elements&, double)>
void BM_Element(benchmark::State& state, double lo, double hi) {
  const auto e = suspension::make_elements(VehicleParams{});
  std::array<double, kPoints> x{};
  for (int i = 0; i < kPoints; ++i) x[i] = lo + (hi - lo) * i / (kPoints - 1);
  int i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Element(e, x[i]));
    i = (i + 1) % kPoints;
  }
  state.SetItemsProcessed(state.iterations());
}
// registered in main(): the element is a template argument, so each call inlines
void register_elements() {
  benchmark::RegisterBenchmark("BM_Element/lateral_spring", BM_Element<suspension::lateral_spring>, -0.6, 0.6);
  benchmark::RegisterBenchmark("BM_Element/vertical_spring", BM_Element<suspension::vertical_spring>, -1.5, 3.5);
  benchmark::RegisterBenchmark("BM_Element/snubber", BM_Element<suspension::snubber>, -1.0, 1.0);
  benchmark::RegisterBenchmark("BM_Element/roll_moment", BM_Element<suspension::roll_moment>, -0.03, 0.03);
  benchmark::RegisterBenchmark("BM_Element/centerplate_friction", BM_Element<suspension::centerplate_friction>, -0.005,
                               0.005);
  benchmark::RegisterBenchmark("BM_Element/tramming_torque", BM_Element<suspension::tramming_torque>, -0.1, 0.1);
}

void BM_TrackInputs(benchmark::State& state) {
  const VehicleParams vp;
  const WheelRailParams wp;
  track::TrackSpec ts;
  ts.curve_deg = 5.0;
  ts.segments = {{2 * ts.rail_length, 0, 0, 0, 0, 0}, {100 * ts.rail_length, 1.5, 0, 0.5, 0.5, 0}};
  const track::Geometry g(ts);
  const auto car = track::CarGeometry::of(vp, wp, ts);
  double s = 0.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(track::inputs_at(g, car, s, 264.0));
    s += 2.64;  // 10 ms at 15 mph
    if (s > 90 * ts.rail_length) s = 0.0;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TrackInputs);

// --- timeseries.csv's numbers -----------------------------------------------------------------

// the channels of the sample run's first 2,000 samples (every step): the numbers a run writes
const std::vector<double>& channel_values() {
  static const std::vector<double> values = [] {
    std::vector<double> v;
    RunOptions o;
    o.observer = [&](const integrate::Sample&, const output::Channels& c) {
      if (v.size() < 2000 * c.size()) v.insert(v.end(), c.begin(), c.end());
    };
    (void)run_scenario(load_scenario("", {}), o);
    return v;
  }();
  return values;
}

// one number of a timeseries.csv row at the default 6 digits: io::format_general (what the
// recorder writes) against std::to_chars, whose text it is byte for byte (tests/test_io.cpp)
void BM_TimeseriesNumber(benchmark::State& state, bool fast) {
  const std::vector<double>& values = channel_values();
  char buf[40];
  std::size_t i = 0, bytes = 0;
  for (auto _ : state) {
    const double v = values[i];
    const char* end = fast ? io::format_general(buf, v, 6)
                           : std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 6).ptr;
    benchmark::DoNotOptimize(end);
    bytes += static_cast<std::size_t>(end - buf);
    i = i + 1 == values.size() ? 0 : i + 1;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["bytes_per_number"] = static_cast<double>(bytes) / static_cast<double>(state.iterations());
}
BENCHMARK_CAPTURE(BM_TimeseriesNumber, format_general, true);
BENCHMARK_CAPTURE(BM_TimeseriesNumber, to_chars, false);

}  // namespace

int main(int argc, char** argv) {
  register_elements();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
