/// @file plant_descriptor.hpp
/// What the rest of resbed may know about a plant: the only plant
/// information the scenario loader, the links, the attacker's checks, the
/// plant node shell and the run summary read. Every plant kind computes it
/// from its own spec (registry.hpp); nothing outside a plant kind reads the
/// kind's spec except model-based agents of the same chapter.
#pragma once

#include <string>
#include <vector>

#include "resbed/spec/choices.hpp"

namespace resbed {

/// Process noise the plant node draws once per sample interval and holds on
/// [t_k, t_{k+1}) (plant/noise_source.hpp).
struct NoiseSpec {
  enum class Kind {
    kNone,         ///< "none": w = 0
    kUniformBall,  ///< "uniform_ball": w uniform in the ball ||w||^2 <= bound_sq
  };
  Kind kind = Kind::kNone;
  double bound_sq = 0.0;
};

/// The scenario names of the noise kinds.
inline const spec::Choices<NoiseSpec::Kind> kNoiseKinds{
    "noise kind", {{"none", NoiseSpec::Kind::kNone}, {"uniform_ball", NoiseSpec::Kind::kUniformBall}}};

/// The sensor of one agent: one or more measurement channels, each a vector.
struct SensorDescriptor {
  int agent = 0;                   ///< agent id (1..N) that receives it
  std::vector<int> channel_sizes;  ///< rows of each channel, in channel order
  /// m_i: the stacked measurement size.
  int output_size() const {
    int m = 0;
    for (int s : channel_sizes) m += s;
    return m;
  }
};

struct PlantDescriptor {
  /// Recorded true state (traces/true_state.csv columns after step, time).
  std::vector<std::string> state_names;
  /// n_x: the leading true-state entries that state estimates are compared
  /// with (mse metrics of run_summary.hpp); 0 when no agent estimates the state.
  int compared_state_size = 0;
  /// Actuation input channels c = 0..: the number of entries of each. The
  /// model's input u stacks them in channel order.
  std::vector<int> input_channel_sizes;
  /// Sensors, ascending by agent id; an agent without a sensor has none here.
  std::vector<SensorDescriptor> sensors;
  /// Process noise drawn by the plant node (size: the model's noise_size()).
  NoiseSpec noise;
  /// Names of the seeds the model derives from the root seed besides
  /// "plant.noise" (recorded in summary.json derived_seeds).
  std::vector<std::string> derived_seeds;

  /// The sensor of `agent`, or nullptr.
  const SensorDescriptor* sensor_of(int agent) const {
    for (const SensorDescriptor& s : sensors)
      if (s.agent == agent) return &s;
    return nullptr;
  }
  int input_size() const {
    int n = 0;
    for (int s : input_channel_sizes) n += s;
    return n;
  }
};

}  // namespace resbed
