/// @file scenario_test_support.hpp
/// Unit-test helpers for scenario files: expect a ScenarioError, and check
/// that every bad fixture of a folder is rejected with its specific error
/// (HELICS-style: each fixture has a row naming line, key and reason).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>

#include "resbed/errors.hpp"
#include "resbed/scenario.hpp"

namespace resbed::test_support {

/// Runs `f`, expects a ScenarioError and returns it.
template <typename F>
ScenarioError expect_error(F&& f) {
  try {
    f();
  } catch (const ScenarioError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected ScenarioError, got other exception: " << e.what();
    return ScenarioError("", 0, "", "");
  }
  ADD_FAILURE() << "expected ScenarioError, nothing thrown";
  return ScenarioError("", 0, "", "");
}

/// The expected error of one bad fixture: line, key path, a substring of the reason.
struct ExpectedError {
  int line;
  std::string key;
  std::string reason;
};

/// Every *.yaml of `dir` must be listed in `cases` and be rejected by
/// load_scenario() with exactly that file, line and key and a reason
/// containing the expected text; every listed fixture must exist.
inline void expect_bad_fixtures(const std::string& dir, const std::map<std::string, ExpectedError>& cases) {
  std::set<std::string> seen;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    const std::string file = entry.path().filename().string();
    seen.insert(file);
    SCOPED_TRACE(file);
    const auto it = cases.find(file);
    ASSERT_NE(it, cases.end()) << "fixture " << file << " has no entry in the table";
    const std::string path = entry.path().string();
    const ScenarioError e = expect_error([&] { load_scenario(path); });
    const std::string prefix = path + ":" + std::to_string(it->second.line) + ": " + it->second.key + ": ";
    EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix) << e.what();
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.line(), it->second.line) << e.what();
    EXPECT_EQ(e.key(), it->second.key) << e.what();
    EXPECT_NE(e.reason().find(it->second.reason), std::string::npos) << e.what();
  }
  for (const auto& [file, c] : cases) EXPECT_TRUE(seen.count(file)) << "missing fixture " << file;
}

/// Writes `text` to a file in the temp directory and returns its path.
inline std::string write_temp(const std::string& name, const std::string& text) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / ("resbed_test_" + name);
  std::ofstream(p) << text;
  return p.string();
}

}  // namespace resbed::test_support
