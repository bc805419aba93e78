/// @file test_registry.cpp
/// The kind registry: every registered kind's field list reads and writes its
/// spec so that load -> write -> load keeps every field (compared field by
/// field) of every good fixture and committed scenario; every registered kind
/// is exercised by at least one of them; kind lists in messages, key lists
/// and gains-file whitelists come from it.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "chapters/ch5/ch5_specs.hpp"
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
  // A process layout (deployment:, process_layout.hpp) is kept by the written form too.
  out.push_back({(root / "tests/fixtures/good/grid_minimal.yaml").string(),
                 {"deployment.agents_per_process=2", "deployment.middleboxes=3", "deployment.discovery=mesh"}});
  return out;
}

/// A good file as a process would see it: loaded (for its design, when its
/// gains file is designed on the fly).
Scenario load_good(const std::string& path, const std::vector<std::string>& sets) {
  try {
    return load_scenario(path, sets);
  } catch (const ScenarioError&) {
    if (!missing_gains_file(path, sets)) throw;
    return load_scenario_for_design(path, sets);
  }
}

TEST(Registry, LoadWriteLoadKeepsEveryFieldOfEveryKind) {
  std::set<std::string> plants, agents, designs, attacks;
  for (const auto& [path, sets] : good_files()) {
    SCOPED_TRACE(path);
    const Scenario a = load_good(path, sets);
    const std::string first = scenario_to_yaml(a);
    const Scenario b = load_scenario(test_support::write_temp("registry_roundtrip.yaml", first));
    // Field by field, from each kind's field list and the generic parts: a
    // field the written form loses or changes is named here.
    EXPECT_EQ(scenario_differences(a, b), std::vector<std::string>{});
    EXPECT_EQ(scenario_to_yaml(b), first);
    EXPECT_EQ(a.links(), b.links());
    for (const AgentSpec& ag : a.agents) agents.insert(ag.algorithm);
    for (const AttackSpec& at : a.attacks) attacks.insert(at.kind);
    plants.insert(a.plant.model);
    if (a.design) designs.insert(a.design->kind);
  }
  // Every registered kind is covered: a kind added without a good fixture fails here.
  const Registry& reg = registry();
  for (const std::string& k : reg.plant_kinds()) EXPECT_TRUE(plants.count(k)) << "plant kind " << k << " has no good fixture";
  for (const std::string& k : reg.agent_kinds()) EXPECT_TRUE(agents.count(k)) << "agent kind " << k << " has no good fixture";
  for (const std::string& k : reg.design_kinds()) EXPECT_TRUE(designs.count(k)) << "design kind " << k << " has no good fixture";
  for (const std::string& k : reg.attack_kinds()) EXPECT_TRUE(attacks.count(k)) << "attack kind " << k << " has no good fixture";
}

TEST(Registry, ScenarioDifferencesNameTheField) {
  const Scenario a = load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/ch5_simulation_mu5.yaml");
  EXPECT_EQ(scenario_differences(a, a), std::vector<std::string>{});
  // The field of issue 26: a written scenario without mu runs with the default 50.
  Scenario b = a;
  b.agents[0].spec.as_mut<ch5::SecureKFilterSpec>().config.estimator.mu = 50.0;
  EXPECT_EQ(scenario_differences(a, b), std::vector<std::string>{"agents[0].secure_kfilter.mu: 5 != 50"});
  // A generic part, an enum and a nested field.
  Scenario c = a;
  c.lockstep.step_timeout_s = 7.0;
  c.plant.spec.as_mut<ch5::RobotArmSpec>().arm.disturbance_scale = ch5::DisturbanceScale::kTorque;
  c.agents[0].spec.as_mut<ch5::SecureKFilterSpec>().config.desired.amplitude = 0.25;
  EXPECT_EQ(scenario_differences(a, c),
            (std::vector<std::string>{"plant.disturbance_scale: per_unit_inertia != torque",
                                      "agents[0].secure_kfilter.desired.amplitude: 0.5 != 0.25",
                                      "lockstep.step_timeout: 10 != 7"}));
}

TEST(Registry, EveryKindListsItsFieldsWithoutAScenario) {
  const Registry& reg = registry();
  for (const std::string& k : reg.plant_kinds()) EXPECT_FALSE(reg.plant(k)->fields.keys.empty()) << k;
  for (const std::string& k : reg.design_kinds()) EXPECT_FALSE(reg.design(k)->fields.keys.empty()) << k;
  for (const std::string& k : reg.attack_kinds()) EXPECT_FALSE(reg.attack(k)->fields.keys.empty()) << k;
  EXPECT_EQ(reg.attack("fdi")->fields.keys, (std::vector<std::string>{"bias", "scale", "value", "signal"}));
  const AgentKindEntry& luenberger = *reg.agent("luenberger");
  EXPECT_EQ(luenberger.fields.keys, (std::vector<std::string>{"augmented", "K", "L", "L_per_neighbour", "z0"}));
  EXPECT_EQ(luenberger.gain_keys, (std::vector<std::string>{"K", "L"}));
  const std::string skf = spec::describe_fields(reg.agent("secure_kfilter")->fields.schema);
  EXPECT_NE(skf.find("mu: number >= 1, default 50: the high gain mu of the K-filters\n"), std::string::npos) << skf;
  EXPECT_NE(skf.find("order: one of lexicographic | colexicographic, default lexicographic"), std::string::npos) << skf;
  EXPECT_NE(skf.find("desired: map: the desired angle x1d(t) [rad]\n  offset: number, default 0"), std::string::npos) << skf;
  // A range that depends on the scenario is listed by its name, not by the listing context's numbers.
  EXPECT_NE(skf.find("attacked: integer in 0..l-1, default 2"), std::string::npos) << skf;
  const std::string arm = spec::describe_fields(reg.plant("robot_arm")->fields.schema);
  EXPECT_NE(arm.find("sensor_agent: integer in 1..N, default 1: the agent owning the encoders\n"), std::string::npos) << arm;
}

TEST(Registry, KindListsInMessagesComeFromTheRegistry) {
  const std::string base = std::string(RESBED_SOURCE_DIR) + "/tests/fixtures/good/grid_minimal.yaml";
  auto reason = [&](const std::string& set) {
    return test_support::expect_error([&] { load_scenario(base, {set}); }).reason();
  };
  const Registry& reg = registry();
  EXPECT_NE(reason("plant.model=nope").find("(supported: " + spec::join(reg.plant_kinds()) + ")"), std::string::npos);
  EXPECT_NE(reason("agents[0].algorithm=nope").find("(supported: " + spec::join(reg.agent_kinds()) + ")"),
            std::string::npos);
  EXPECT_NE(reason("design={kind: nope}").find("(supported: " + spec::join(reg.design_kinds()) + ")"), std::string::npos);
  EXPECT_NE(reason("attacks=[{name: a, kind: nope, links: ['estimate:*']}]")
                .find("(supported: " + spec::join(reg.attack_kinds()) + ")"),
            std::string::npos);
  // A misspelt kind gets a suggestion.
  EXPECT_NE(reason("agents[0].algorithm=luenburger").find("did you mean 'luenberger'?"), std::string::npos);
  // Every agent kind's section is an allowed key of an agent, and only its own section is accepted.
  for (const std::string& k : reg.agent_kinds()) {
    if (k == "luenberger") continue;
    EXPECT_NE(reason("agents[0]." + k + "={}").find("does not belong to algorithm 'luenberger'"), std::string::npos) << k;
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

TEST(Registry, RejectsDuplicateKindsTwoDefaultsAndKindsWithoutFields) {
  Registry r;
  auto no_fields = [](spec::Archive&, LinearExosystemSpec&, const PlantParseContext&) {};
  PlantKind<LinearExosystemSpec> p;
  p.name = "x";
  p.fields = no_fields;
  r.add_plant(p);
  EXPECT_THROW(r.add_plant(p), Error);
  AgentKind<double> a;
  a.fields = [](spec::Archive& ar, double& v, const AgentParseContext&) { ar.visit("v", v); };
  a.name = "a";
  a.is_default = true;
  r.add_agent(a);
  a.name = "b";
  r.add_agent(a);
  EXPECT_THROW(r.default_agent(), Error);
  a.name = "c";
  a.fields = nullptr;
  EXPECT_THROW(r.add_agent(a), Error);
  AttackKind<double> at;
  at.name = "jam";
  at.fields = [](spec::Archive& ar, double& v, const AttackParseContext&) { ar.visit("v", v); };
  at.make = [](const double&, const AttackSetup&) -> std::unique_ptr<Attack> { return nullptr; };
  r.add_attack(at);
  EXPECT_THROW(r.add_attack(at), Error);
  at.name = "no_factory";
  at.make = nullptr;
  EXPECT_THROW(r.add_attack(at), Error);
  EXPECT_EQ(r.attack_kinds(), std::vector<std::string>{"jam"});
  // A field list that lists a key twice is rejected at registration, naming the kind.
  a.name = "d";
  a.fields = [](spec::Archive& ar, double& v, const AgentParseContext&) { ar.visit("v", v), ar.visit("v", v); };
  try {
    r.add_agent(a);
    ADD_FAILURE() << "registered";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("kind 'd'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'v' is listed twice"), std::string::npos) << e.what();
  }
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
