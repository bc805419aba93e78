/// @file test_ch3_scenario.cpp
/// Chapter 3's scenario sections reject every bad fixture
/// (chapters/ch3/tests/fixtures/bad) with its specific error.
#include <gtest/gtest.h>

#include "tests/support/scenario_test_support.hpp"

namespace resbed {
namespace {

const std::string kFixtures = std::string(RESBED_SOURCE_DIR) + "/chapters/ch3/tests/fixtures";

const std::map<std::string, test_support::ExpectedError> kBadCases = {
    {"ch3_D1_wrong_shape.yaml", {13, "plant.sensors[1].D1", "expected 1x2 (m x p_i with m = 1 (rows of C), p_i = 2 (size of S)), got 1x1"}},
    {"ch3_three_stage_on_linear_plant.yaml", {17, "agents[0].algorithm", "algorithm 'three_stage' needs plant.model ch3_multi_disturbance"}},
};

TEST(Ch3Scenario, EveryBadFixtureIsRejectedPrecisely) { test_support::expect_bad_fixtures(kFixtures + "/bad", kBadCases); }

}  // namespace
}  // namespace resbed
