/// @file ch6_specs.hpp
/// The scenario sections of chapter 6's kinds (their field lists in
/// ch6_plant_kind.cpp and ch6_agent_kinds.cpp; docs: chapters/ch6/README.md):
///
///   plant `double_pendulum_group`: the followers' (6.77) as one composite
///       plant; body b is measured by agent `agent` (one channel, [y_1, y_2])
///       and driven through input channel b (two torques);
///   agent `containment_nussbaum`: follower i's controller
///       (containment_nussbaum_follower.hpp) with the parameters of
///       ContainmentNussbaumParams;
///   agent `containment_leader`: a leader (containment_leader.hpp), no sensor.
#pragma once

#include <vector>

#include "chapters/ch6/containment_leader.hpp"
#include "chapters/ch6/containment_nussbaum_law.hpp"
#include "chapters/ch6/double_pendulum_model.hpp"
#include "resbed/spec/choices.hpp"

namespace resbed::ch6 {

/// The scenario names of the modes of chapter 6's kinds.
inline const spec::Choices<GainMode> kGainModes{"gain", {{"nussbaum", GainMode::kNussbaum}, {"fixed", GainMode::kFixedSign}}};
inline const spec::Choices<EventTrigger::Mode> kCommunications{
    "communication", {{"event", EventTrigger::Mode::kEvent}, {"continuous", EventTrigger::Mode::kContinuous}}};
inline const spec::Choices<LeaderStart> kLeaderStarts{
    "start", {{"zero", LeaderStart::kZero}, {"steady_state", LeaderStart::kSteadyState}}};

struct PendulumGroupSpec {
  /// One body per follower; body b drives input channel b. The sensor id of
  /// each body is its measuring agent.
  std::vector<DoublePendulumParams> bodies;
};

struct ContainmentFollowerSpec {
  ContainmentNussbaumParams params = ContainmentNussbaumParams::thesis_section_6_5();
};

struct ContainmentLeaderSpec {
  LeaderReference reference;     ///< phase = π phase_pi
  std::vector<double> phase_pi;  ///< as written (round trip without dividing by π)
  double lambda = 0.05;
  double sigma = 1.0;
  EventTrigger::Mode communication = EventTrigger::Mode::kEvent;
  LeaderStart start = LeaderStart::kZero;
  IntegratorSpec integrator{1e-10, 1e-12, 0.0, 100000};
};

}  // namespace resbed::ch6
