// Plant kind `fmu` (plant/fmu/): the test FMUs of tests/fmu/ against the
// built-in plants they export, Model Exchange and Co-Simulation, the FMU's
// run-time failures, and every validation error of its bad fixtures.
// Built into test_plant (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "plant/fmu/fmu_archive.hpp"
#include "plant/fmu/fmu_spec.hpp"
#include "plant/fmu/model_description.hpp"
#include "plant/noise_source.hpp"
#include "plant/plant_node.hpp"
#include "plant/plant_stepper.hpp"
#include "resbed/errors.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/node.hpp"
#include "resbed/rng.hpp"
#include "resbed/scenario.hpp"
#include "../../support/scenario_test_support.hpp"

namespace resbed {
namespace {

namespace fs = std::filesystem;

const std::string kSource = RESBED_SOURCE_DIR;
const std::string kFmus = RESBED_FMU_DIR;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

/// A fresh folder for one test's unpacked FMU.
std::string work_folder(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("resbed_test_fmu_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p.string();
}

/// ch6_no_faults with the plant replaced by the double pendulum FMU (`interface`).
std::string ch6_fmu_scenario(const std::string& interface) {
  const std::string base = read_text(kSource + "/scenarios/ch6_containment.yaml");
  const std::size_t plant = base.find("\nplant:\n"), topology = base.find("\ntopology:\n");
  // The built-in plant's keys become the agents' model (the followers read it).
  std::string bodies;
  std::istringstream lines(base.substr(plant + 8, topology - plant - 8));
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("  model:", 0) != 0 && line.rfind("  integrator:", 0) != 0) bodies += "\n  " + line;
  std::string text = base.substr(0, plant) + R"(
plant:
  model: fmu
  path: )" + kFmus + R"(/double_pendulum.fmu
  interface: )" + interface + R"(
  inputs: [[u1_1, u1_2], [u2_1, u2_2], [u3_1, u3_2]]
  sensors:
    - {agent: 1, channels: [[y1_1, y1_2]]}
    - {agent: 2, channels: [[y2_1, y2_2]]}
    - {agent: 3, channels: [[y3_1, y3_2]]}
  integrator: {rtol: 1.0e-10, atol: 1.0e-12}
  agents_model:
    model: double_pendulum_group)" + bodies + base.substr(topology);
  text = replace_all(text, "\nattacks:\n", "\nattacks: []\nunused_attacks:\n");
  const std::size_t cut = text.find("\nunused_attacks:\n");
  const std::size_t next = text.find("\nrecording:", cut);
  return test_support::write_temp("ch6_fmu_" + interface + ".yaml", text.substr(0, cut) + text.substr(next));
}

/// Steps two plants side by side over `steps` lockstep steps, with the same
/// noise draws and the inputs u_k = -gain * y_k (every input channel driven
/// by the stacked measurements, repeated), and returns the largest absolute
/// difference of states and measurements. Prints each plant's cost per step
/// (advance() and the measurements; docs/performance.md), asserts nothing about it.
double largest_difference(const Scenario& a, const Scenario& b, int steps, double gain) {
  using Clock = std::chrono::steady_clock;
  Clock::duration cost_a{}, cost_b{};
  const auto ma = make_plant_model(a, work_folder("a")), mb = make_plant_model(b, work_folder("b"));
  auto sa = make_plant_stepper(ma, a.plant.integrator), sb = make_plant_stepper(mb, b.plant.integrator);
  NoiseSource noise(a.plant.descriptor.noise, ma->noise_size(), derive_seed(a.seed, "plant.noise"));
  EXPECT_EQ(ma->noise_size(), mb->noise_size());
  EXPECT_EQ(ma->state_names(), mb->state_names());
  double worst = 0.0;
  Eigen::VectorXd w = Eigen::VectorXd::Zero(ma->noise_size());
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) {
      std::vector<double> y;
      for (int s : ma->sensor_ids())
        for (std::size_t c = 0; c < ma->channel_sizes(s).size(); ++c) {
          const Eigen::VectorXd v = sa->measure(s, static_cast<int>(c));
          y.insert(y.end(), v.data(), v.data() + v.size());
        }
      Eigen::VectorXd u(ma->input_size());
      for (Eigen::Index i = 0; i < u.size(); ++i) u[i] = -gain * y[static_cast<std::size_t>(i) % y.size()];
      const Clock::time_point t0 = Clock::now();
      sa->advance(k * a.step, u, w);
      const Clock::time_point t1 = Clock::now();
      sb->advance(k * a.step, u, w);
      cost_a += t1 - t0;
      cost_b += Clock::now() - t1;
    }
    worst = std::max(worst, (sa->state() - sb->state()).cwiseAbs().maxCoeff());
    for (int s : ma->sensor_ids())
      for (std::size_t c = 0; c < ma->channel_sizes(s).size(); ++c) {
        const Clock::time_point t0 = Clock::now();
        const Eigen::VectorXd ya = sa->measure(s, static_cast<int>(c));
        const Clock::time_point t1 = Clock::now();
        const Eigen::VectorXd yb = sb->measure(s, static_cast<int>(c));
        cost_a += t1 - t0;
        cost_b += Clock::now() - t1;
        worst = std::max(worst, (ya - yb).cwiseAbs().maxCoeff());
      }
    w = noise.draw();
  }
  auto us = [&](Clock::duration d) { return std::chrono::duration<double, std::micro>(d).count() / steps; };
  std::printf("per-step cost over %d steps: %s %.2f us, %s %s %.2f us (largest difference %.3g)\n", steps,
              a.plant.model.c_str(), us(cost_a), b.plant.model.c_str(),
              b.plant.model == "fmu" ? fmu::interface_name(b.plant.as<FmuSpec>().chosen()) : "", us(cost_b), worst);
  return worst;
}

std::vector<std::string> fmu_grid(const std::string& interface) {
  return {"plant.path=" + kFmus + "/linear_exosystem.fmu", "plant.interface=" + interface};
}

TEST(FmuPlant, FlagshipModelExchangeMatchesTheBuiltInPlant) {
  const Scenario builtin = load_scenario(kSource + "/scenarios/grid_luenberger.yaml");
  const Scenario fmu = load_scenario(kSource + "/scenarios/fmu_grid_luenberger.yaml", fmu_grid("model_exchange"));
  EXPECT_EQ(fmu.plant.descriptor.state_names, builtin.plant.descriptor.state_names);
  EXPECT_EQ(fmu.plant.descriptor.compared_state_size, builtin.plant.descriptor.compared_state_size);
  EXPECT_LT(largest_difference(builtin, fmu, 2000, 0.0), 1e-8);  // 2 s, noise held per step
}

/// The built-in plant at rtol 1e-12, atol 1e-14: the reference of the
/// Co-Simulation FMUs' accuracy (CVODE at the scenarios' own tolerances,
/// restarted at every step by the noise or the inputs, is itself ~1e-5 off
/// after 2 s, far more than the FMU's RK4).
std::vector<std::string> tight_integrator() {
  return {"plant.integrator.rtol=1e-12", "plant.integrator.atol=1e-14"};
}

TEST(FmuPlant, FlagshipCoSimulationWithinItsSolversAccuracy) {
  const Scenario builtin = load_scenario(kSource + "/scenarios/grid_luenberger.yaml", tight_integrator());
  const Scenario fmu = load_scenario(kSource + "/scenarios/fmu_grid_luenberger.yaml", fmu_grid("co_simulation"));
  EXPECT_EQ(fmu.plant.as<FmuSpec>().interface, FmuInterfaceChoice::kCoSimulation);
  // RK4, 10 substeps of 0.1 ms per step (tests/fmu/README.md).
  EXPECT_LT(largest_difference(builtin, fmu, 2000, 0.0), 1e-8);
}

TEST(FmuPlant, DoublePendulumModelExchangeAndCoSimulationMatchTheBuiltInPlant) {
  const Scenario builtin = load_scenario(kSource + "/scenarios/ch6_no_faults.yaml");
  const Scenario tight = load_scenario(kSource + "/scenarios/ch6_no_faults.yaml", tight_integrator());
  const Scenario me = load_scenario(ch6_fmu_scenario("model_exchange"));
  const Scenario cs = load_scenario(ch6_fmu_scenario("co_simulation"));
  EXPECT_EQ(me.plant.descriptor.input_channel_sizes, builtin.plant.descriptor.input_channel_sizes);
  // inputs u = -0.5 y: the pendulums' inputs change every step, CVODE restarts each time
  EXPECT_LT(largest_difference(builtin, me, 1000, 0.5), 1e-8);
  EXPECT_LT(largest_difference(tight, cs, 1000, 0.5), 1e-8);
}

TEST(FmuPlant, DefaultInterfaceIsModelExchangeAndTheStatesAreTheContinuousStates) {
  const Scenario s = load_scenario(kSource + "/scenarios/fmu_grid_luenberger.yaml",
                                   {"plant.path=" + kFmus + "/linear_exosystem.fmu", "plant.interface=default"});
  EXPECT_EQ(s.plant.as<FmuSpec>().interface, FmuInterfaceChoice::kModelExchange);
  const Scenario cs_only = load_scenario(kSource + "/scenarios/fmu_grid_luenberger.yaml",
                                         {"plant.path=" + kFmus + "/linear_exosystem_cs_only.fmu", "plant.interface=default"});
  EXPECT_EQ(cs_only.plant.as<FmuSpec>().interface, FmuInterfaceChoice::kCoSimulation);
  EXPECT_EQ(s.plant.as<FmuSpec>().description.states.size(), 8u);
}

TEST(FmuPlant, AnFmuErrorNamesTheFunctionAndTheFmusMessage) {
  for (const std::string& interface : {std::string("model_exchange"), std::string("co_simulation")}) {
    SCOPED_TRACE(interface);
    std::vector<std::string> sets = fmu_grid(interface);
    sets.push_back("plant.parameters=[{name: fail_at_time, value: 0.0105}]");
    const Scenario s = load_scenario(kSource + "/scenarios/fmu_grid_luenberger.yaml", sets);
    const auto model = make_plant_model(s, work_folder("fail"));
    auto stepper = make_plant_stepper(model, s.plant.integrator);
    const Eigen::VectorXd w = Eigen::VectorXd::Zero(4);
    int k = 1;
    try {
      for (; k <= 100; ++k) stepper->advance(k * s.step, Eigen::VectorXd(0), w);
      ADD_FAILURE() << "no failure";
    } catch (const RunError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(interface == "co_simulation" ? "fmi2DoStep returned fmi2Error" : "fmi2GetDerivatives returned fmi2Error"),
                std::string::npos) << what;
      EXPECT_NE(what.find("deliberate failure at t = "), std::string::npos) << what;
      EXPECT_EQ(k, interface == "co_simulation" ? 12 : 11) << what;  // the step that crosses t = 0.0105
    }
  }
}

/// A ball dropped from h = 1 (tests/fmu/bouncing_ball.c), bouncing with
/// e = 0.8: its height and speed between the bounces, in closed form.
Eigen::Vector2d ball(double t) {
  const double g = 9.81, e = 0.8;
  double t0 = 0.0, h0 = 1.0, v0 = 0.0;
  for (;;) {
    // next impact from (t0, h0, v0): h0 + v0 s - g s^2 / 2 = 0
    const double s = (v0 + std::sqrt(v0 * v0 + 2.0 * g * h0)) / g;
    if (t < t0 + s) break;
    v0 = e * g * s - e * v0;  // -e times the impact speed v0 - g s
    t0 += s;
    h0 = 0.0;
  }
  const double s = t - t0;
  return Eigen::Vector2d(h0 + v0 * s - 0.5 * g * s * s, v0 - g * s);
}

TEST(FmuPlant, ModelExchangeLocatesStateEventsAndTakesTimeEvents) {
  const spec::Node n = spec::parse_yaml("model: fmu\npath: " + kFmus + "/bouncing_ball.fmu\n"
                                        "sensors:\n  - {agent: 1, channels: [[height]]}\n"
                                        "state_names: [h, v, bounces, marks, mark_time]\n", "ball.yaml");
  const PlantKindEntry* kind = registry().plant("fmu");
  ASSERT_NE(kind, nullptr);
  const AnySpec spec = kind->fields.read(n, "plant", PlantParseContext{1, 0.001}, {"model"});
  const auto model = kind->make_model(spec, PlantSetup{0.001, 1.5, 1, work_folder("ball")});
  IntegratorSpec tight;
  tight.rtol = 1e-10;
  tight.atol = 1e-12;
  auto stepper = make_plant_stepper(model, tight);
  double worst = 0.0;
  for (int k = 1; k <= 1500; ++k) {
    stepper->advance(k * 0.001, Eigen::VectorXd(0), Eigen::VectorXd(0));
    const Eigen::VectorXd& x = stepper->state();
    worst = std::max(worst, (x.head(2) - ball(k * 0.001)).cwiseAbs().maxCoeff());
    EXPECT_DOUBLE_EQ(stepper->measure(1, 0)[0], x[0]);
    if (k == 300) {
      EXPECT_EQ(x[3], 0.0) << "the time event at 0.3005 s before its step";
    }
    if (k == 301) {
      EXPECT_EQ(x[4], 0.3005) << "the time event taken at its time, inside the step";
    }
  }
  EXPECT_LT(worst, 1e-6);  // the bounces at 0.4515 s and 1.174 s located by CVODE's root finding
  EXPECT_EQ(stepper->state()[2], 2.0);
  EXPECT_EQ(stepper->state()[3], 1.0);
}

TEST(FmuPlant, ModelDescriptionParts) {
  const fmu::FmuArchive zip(kFmus + "/double_pendulum.fmu");
  const fmu::ModelDescription md = fmu::parse_model_description(zip.read("modelDescription.xml", 1 << 20));
  EXPECT_EQ(md.fmi_version, "2.0");
  ASSERT_TRUE(md.model_exchange && md.co_simulation);
  EXPECT_EQ(md.model_exchange->model_identifier, "double_pendulum");
  ASSERT_EQ(md.states.size(), 12u);
  EXPECT_EQ(md.variables[static_cast<std::size_t>(md.states[3])].name, "f1.y2dot");
  EXPECT_EQ(md.variables[static_cast<std::size_t>(md.derivatives[3])].name, "der(f1.y2dot)");
  EXPECT_THROW(fmu::parse_model_description("<fmiModelDescription fmiVersion=\"1.0\"/>"), fmu::FmuError);
  EXPECT_THROW(fmu::parse_model_description("not xml <"), fmu::FmuError);
}

TEST(FmuPlant, EveryBadFixtureHasItsOwnError) {
  const fs::path dir = work_folder("fixtures");
  for (const auto& entry : fs::directory_iterator(kSource + "/tests/fixtures/fmu/bad"))
    std::ofstream(dir / entry.path().filename())
        << replace_all(replace_all(read_text(entry.path().string()), "@FMU_DIR@", kFmus), "@SOURCE_DIR@", kSource);
  test_support::expect_bad_fixtures(dir.string(), {
      {"fmu_missing.yaml", {3, "plant.path", "no FMU file"}},
      {"fmu_not_a_zip.yaml", {3, "plant.path", "not a zip archive"}},
      {"fmu_no_model_description.yaml", {3, "plant.path", "has no modelDescription.xml"}},
      {"fmu_fmi3.yaml", {3, "plant.path", "FMI version '3.0' is not supported"}},
      {"fmu_needs_execution_tool.yaml", {3, "plant.path", "needs its modelling tool to run (needsExecutionTool)"}},
      {"fmu_no_linux64_binary.yaml", {3, "plant.path", "has no binaries/linux64/linear_exosystem.so"}},
      {"fmu_interface_not_offered.yaml", {4, "plant.interface", "does not offer model_exchange (it offers co_simulation)"}},
      {"fmu_variable_misspelt.yaml", {5, "plant.parameters[0].name", "has no variable 'fail_at_tim' (did you mean 'fail_at_time'?)"}},
      {"fmu_input_not_an_input.yaml", {4, "plant.inputs[0][0]", "'x1' is not an input of the FMU (its causality is local)"}},
      {"fmu_sensor_not_an_output.yaml", {5, "plant.sensors[0].channels[0][1]", "'gamma1' is not an output of the FMU (its causality is input)"}},
      {"fmu_channel_size_mismatch.yaml", {4, "plant.sensors", "agent 2 expects channels of sizes [2]"}},
  });
}

}  // namespace
}  // namespace resbed
