/// @file test_registry.cpp
/// The kind registry: every registered kind parses and writes its own spec
/// so that parse -> write -> parse is the identity on every good fixture and
/// committed scenario; every registered kind is exercised by at least one of
/// them; kind lists in messages and gains-file whitelists come from it.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "plant/linear_exosystem/linear_exosystem_spec.hpp"
#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"
#include "tests/support/scenario_test_support.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

/// Every good fixture and committed scenario, with the overrides that reach
/// the kinds they do not use as written.
std::vector<std::pair<std::string, std::vector<std::string>>> good_files() {
  const fs::path root = RESBED_SOURCE_DIR;
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  std::vector<fs::path> dirs{root / "scenarios", root / "tests/fixtures/good"};
  for (const auto& chapter : fs::directory_iterator(root / "chapters"))
    if (fs::is_directory(chapter.path() / "tests/fixtures/good")) dirs.push_back(chapter.path() / "tests/fixtures/good");
  for (const fs::path& dir : dirs)
    for (const auto& e : fs::directory_iterator(dir))
      if (e.path().extension() == ".yaml") out.push_back({e.path().string(), {}});
  std::sort(out.begin(), out.end());
  // The flagship's design section as the other Luenberger kind.
  out.push_back({(root / "scenarios/grid_luenberger.yaml").string(), {"design.kind=luenberger_hinf", "design.design_L=true"}});
  return out;
}

TEST(Registry, ParseWriteParseIsTheIdentityForEveryKind) {
  std::set<std::string> plants, agents, designs;
  for (const auto& [path, sets] : good_files()) {
    SCOPED_TRACE(path);
    Scenario a;
    try {
      a = load_scenario(path, sets);
    } catch (const ScenarioError& e) {
      // A scenario whose gains file is designed on the fly: load it as for the design.
      if (!missing_gains_file(path, sets)) throw;
      a = load_scenario_for_design(path, sets);
    }
    const std::string first = scenario_to_yaml(a);
    const Scenario b = load_scenario(test_support::write_temp("registry_roundtrip.yaml", first));
    EXPECT_EQ(scenario_to_yaml(b), first);
    EXPECT_EQ(a.plant.descriptor.state_names, b.plant.descriptor.state_names);
    EXPECT_EQ(a.links(), b.links());
    for (const AgentSpec& ag : a.agents) {
      EXPECT_EQ(ag.record_size, b.agent(ag.id).record_size);
      agents.insert(ag.estimator);
    }
    plants.insert(a.plant.model);
    if (a.design) designs.insert(a.design->kind);
  }
  // Every registered kind is covered: a kind added without a good fixture fails here.
  const Registry& reg = registry();
  for (const std::string& k : reg.plant_kinds()) EXPECT_TRUE(plants.count(k)) << "plant kind " << k << " has no good fixture";
  for (const std::string& k : reg.agent_kinds()) EXPECT_TRUE(agents.count(k)) << "agent kind " << k << " has no good fixture";
  for (const std::string& k : reg.design_kinds()) EXPECT_TRUE(designs.count(k)) << "design kind " << k << " has no good fixture";
}

TEST(Registry, KindListsInMessagesComeFromTheRegistry) {
  const std::string base = std::string(RESBED_SOURCE_DIR) + "/tests/fixtures/good/grid_minimal.yaml";
  auto reason = [&](const std::string& set) {
    return test_support::expect_error([&] { load_scenario(base, {set}); }).reason();
  };
  const Registry& reg = registry();
  EXPECT_NE(reason("plant.model=nope").find("(supported: " + spec::join(reg.plant_kinds()) + ")"), std::string::npos);
  EXPECT_NE(reason("agents[0].estimator=nope").find("(supported: " + spec::join(reg.agent_kinds()) + ")"),
            std::string::npos);
  EXPECT_NE(reason("design={kind: nope}").find("(supported: " + spec::join(reg.design_kinds()) + ")"), std::string::npos);
  // A misspelt kind gets a suggestion.
  EXPECT_NE(reason("agents[0].estimator=luenburger").find("did you mean 'luenberger'?"), std::string::npos);
  // Every agent kind's section is an allowed key of an agent, and only its own section is accepted.
  for (const std::string& k : reg.agent_kinds()) {
    if (k == "luenberger") continue;
    EXPECT_NE(reason("agents[0]." + k + "={}").find("does not belong to estimator 'luenberger'"), std::string::npos) << k;
  }
}

TEST(Registry, GainsFilesMaySetOnlyTheKindsGains) {
  const std::string g = test_support::write_temp("registry.gains.yaml",
                                                 "section: luenberger\nagents:\n  - {id: 1, K: [[1], [0]], P: [[1]]}\n");
  const std::string sc = test_support::write_temp(
      "registry_gains.yaml",
      "extends: " + std::string(RESBED_SOURCE_DIR) + "/tests/fixtures/good/grid_minimal.yaml\ngains_file: " + g + "\n");
  const ScenarioError e = test_support::expect_error([&] { load_scenario(sc); });
  EXPECT_EQ(e.file(), g);
  EXPECT_EQ(e.key(), "agents[0].P");
  EXPECT_NE(e.reason().find("gains: " + spec::join(registry().agent("luenberger")->gain_keys)), std::string::npos);
  const std::string bad_section = test_support::write_temp("registry_section.gains.yaml", "section: nope\nagents: []\n");
  const ScenarioError s = test_support::expect_error([&] {
    load_scenario(test_support::write_temp(
        "registry_section.yaml",
        "extends: " + std::string(RESBED_SOURCE_DIR) + "/tests/fixtures/good/grid_minimal.yaml\ngains_file: " + bad_section + "\n"));
  });
  EXPECT_NE(s.reason().find(spec::join(registry().agent_kinds())), std::string::npos) << s.what();
}

TEST(Registry, RejectsDuplicateKindsAndTwoDefaults) {
  Registry r;
  PlantKind<LinearExosystemSpec> p{"x", "", {}, {}, {}, {}, {}};
  r.add_plant(p);
  EXPECT_THROW(r.add_plant(p), Error);
  AgentKind<int> a;
  a.name = "a";
  a.is_default = true;
  r.add_agent(a);
  a.name = "b";
  r.add_agent(a);
  EXPECT_THROW(r.default_agent(), Error);
}

TEST(AnySpec, TypedAccessIsChecked) {
  AnySpec s(LinearExosystemSpec{});
  EXPECT_TRUE(s.holds<LinearExosystemSpec>());
  EXPECT_NO_THROW(s.as<LinearExosystemSpec>());
  EXPECT_THROW(s.as<int>(), Error);
  EXPECT_EQ(s.get_if<int>(), nullptr);
  AnySpec copy = s;  // value semantics
  copy.as_mut<LinearExosystemSpec>().A = Eigen::MatrixXd::Ones(1, 1);
  EXPECT_EQ(s.as<LinearExosystemSpec>().A.size(), 0);
  EXPECT_THROW(AnySpec().as<int>(), Error);
}

}  // namespace
}  // namespace resbed
