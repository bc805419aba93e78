/// @file test_ch3_summary.cpp
/// The chapter-3 summary section: the injected bias per agent (bias_phases)
/// and the false alarms, from the declared attacks.
#include <gtest/gtest.h>

#include "chapters/ch3/ch3_summary.hpp"
#include "resbed/scenario.hpp"

namespace resbed {
namespace {

const std::string kFdi = std::string(RESBED_SOURCE_DIR) + "/scenarios/ch3_fdi.yaml";

TEST(Ch3Summary, BiasPhasesOfTheThesisAttacks) {
  // Sensors 2-4: bias 5 from 25 s; sensor 1: bias 10 from 50 s (section 3.6).
  const Scenario sc = load_scenario(kFdi);
  EXPECT_EQ(ch3_bias_phases(sc, 1, 100.0), nlohmann::json::parse("[[0, 50, 0], [50, 100, 10]]"));
  EXPECT_EQ(ch3_bias_phases(sc, 3, 100.0), nlohmann::json::parse("[[0, 25, 0], [25, 100, 5]]"));
  // A shortened run ends its last phase at its end; an onset after the end is not a phase.
  EXPECT_EQ(ch3_bias_phases(sc, 1, 40.0), nlohmann::json::parse("[[0, 40, 0]]"));
}

TEST(Ch3Summary, IntervalsAndOverlappingAttacksAddUp) {
  // Sensor 2: bias 5 from 25 s, and a second bias of -2 on [30, 40): 5, then 3, then 5 again.
  const Scenario sc = load_scenario(kFdi, {"attacks[2]={name: extra, kind: fdi, links: [\"measurement:plant->2\"], "
                                           "intervals: [[30, 40]], bias: -2}"});
  EXPECT_EQ(ch3_bias_phases(sc, 2, 100.0),
            nlohmann::json::parse("[[0, 25, 0], [25, 30, 5], [30, 40, 3], [40, 100, 5]]"));
  EXPECT_DOUBLE_EQ(ch3_injected_bias(sc, 2, 35.0), 3.0);
  EXPECT_DOUBLE_EQ(ch3_injected_bias(sc, 2, 40.0), 5.0);  // [s, e) windows
}

TEST(Ch3Summary, FalseAlarmsAreOnsetsWhileTheOwnSensorIsClean) {
  const Scenario sc = load_scenario(kFdi);
  nlohmann::json summary = nlohmann::json::parse(R"({"sim_time_s": 100, "metrics": {}, "agents": [
      {"id": 1, "detection_times_s": [24.0, 30.0, 50.0]},
      {"id": 2, "detection_times_s": [25.0]}, {"id": 3, "detection_times_s": []}, {"id": 4}]})");
  add_ch3_summary(sc, summary);
  // Agent 1's sensor is clean until 50 s: its alarms at 24 s (before any attack) and at 30 s
  // (while only the other sensors are attacked) are false; the one at 50 s is not.
  EXPECT_EQ(summary["agents"][0]["false_alarms"], 2);
  EXPECT_EQ(summary["agents"][1]["false_alarms"], 0);
  EXPECT_EQ(summary["agents"][0]["bias_phases"], nlohmann::json::parse("[[0, 50, 0], [50, 100, 10]]"));
  EXPECT_EQ(summary["agents"][0]["bias_injected_final"], nlohmann::json::parse("[10.0]"));
}

}  // namespace
}  // namespace resbed
