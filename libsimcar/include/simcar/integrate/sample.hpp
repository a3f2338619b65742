#pragma once
/// \file sample.hpp
/// What an integrator shows its observer at each output time: the time, axle 1's distance,
/// the state, the model's workspace evaluated there and the track inputs. Its own header, so
/// that output/ (channels, measures) reads samples without including the integrators.

#include <functional>

#include "simcar/model/state.hpp"
#include "simcar/model/vehicle.hpp"
#include "simcar/track/inputs.hpp"

namespace simcar::integrate {

/// What an observer sees at each output time (valid during the call only).
struct Sample {
  double time;
  double distance;  ///< of axle 1, in
  const model::State& state;
  const model::Data& data;
  const track::Inputs& inputs;
};
using Observer = std::function<void(const Sample&)>;

}  // namespace simcar::integrate
