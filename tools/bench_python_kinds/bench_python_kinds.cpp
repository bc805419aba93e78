// Google Benchmark of one agent step as the agent shell drives it (update,
// record, actuation, advance, transmission), in-process, for agent 2 of the
// flagship (a 2-row measurement and two neighbours, every value delivered):
//   * kind luenberger (C++, agents/luenberger/), scenarios/grid_luenberger.yaml
//   * kind python running examples/python/luenberger_agent.py,
//     examples/python/grid_luenberger_python.yaml
//   * kind python running a class whose step() only returns its estimate
//     (written to a temporary directory): the binding's share, no numpy work
// and one attacked sample (a 2-entry measurement of agent 1 while the attack
// is active) of examples/python/grid_stealthy_ramp.yaml:
//   * the built-in fdi with signal min(0.05*(t-12), 0.5)
//   * attack kind python running examples/python/stealthy_ramp.py (the same bias)
// The difference is what the Python route costs per agent step (the
// interpreter, the binding and numpy's per-call overhead); the shell, the
// transport and the traces are the same for both and not measured here.
// Not part of ctest. Run: build/bin/bench_python_kinds [--benchmark_repetitions=3]
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "chapters/all.hpp"
#include "resbed/agent_setup.hpp"
#include "resbed/attack.hpp"
#include "resbed/registry.hpp"
#include "resbed/scenario.hpp"

namespace {

void agent_step(benchmark::State& state, const std::string& scenario_file) {
  resbed::chapters::register_all();
  const resbed::Scenario sc = resbed::load_scenario(scenario_file);
  const int id = 2;
  const resbed::AgentSpec& spec = sc.agent(id);
  std::unique_ptr<resbed::AgentAlgorithm> agent =
      resbed::registry().agent(spec.algorithm)->make(spec.spec, resbed::AgentSetup::of(sc, id));
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(2, 0.5);
  Eigen::VectorXd z1 = Eigen::VectorXd::Constant(8, 0.1), z3 = Eigen::VectorXd::Constant(8, -0.1);
  uint32_t k = 0;
  double sum = 0.0;
  for (auto _ : state) {
    resbed::StepInputs in;
    in.at(k, k * sc.step).measure(0, y).from(1, z1).from(3, z3);
    agent->update(in);
    sum += agent->record()[0];
    benchmark::DoNotOptimize(agent->actuation());
    agent->advance(k);
    const std::optional<Eigen::VectorXd> sent = agent->transmission(k);
    if (sent) z1 = z3 = *sent;  // the neighbours agree with it: the estimates stay bounded
    ++k;
  }
  benchmark::DoNotOptimize(sum);
  state.SetLabel(spec.algorithm);
}

/// The Python flagship with every agent running a class that does nothing.
std::string null_agent_scenario() {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "resbed-bench-python-kinds";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "null_agent.py") << "import numpy as np\n"
                                          "class NullAgent:\n"
                                          "    recorded = [f'z{i}' for i in range(8)]\n"
                                          "    def __init__(self, setup, params):\n"
                                          "        self.z = np.zeros(8)\n"
                                          "        self.out = {'record': self.z, 'message': self.z}\n"
                                          "    def step(self, inputs):\n"
                                          "        return self.out\n";
  std::ofstream scenario(dir / "null_agent.yaml");
  scenario << "extends: " RESBED_SOURCE_DIR "/examples/python/grid_luenberger_python.yaml\nagents:\n";
  for (int i = 1; i <= 4; ++i)
    scenario << "  - {id: " << i << ", algorithm: python, python: {module: null_agent, class: NullAgent}}\n";
  return (dir / "null_agent.yaml").string();
}

const std::string kSource = RESBED_SOURCE_DIR;
void cpp_luenberger(benchmark::State& state) { agent_step(state, kSource + "/scenarios/grid_luenberger.yaml"); }
void python_luenberger(benchmark::State& state) {
  agent_step(state, kSource + "/examples/python/grid_luenberger_python.yaml");
}
void python_binding_only(benchmark::State& state) { agent_step(state, null_agent_scenario()); }

void attack_sample(benchmark::State& state, const std::vector<std::string>& overrides) {
  resbed::chapters::register_all();
  const resbed::Scenario sc = resbed::load_scenario(kSource + "/examples/python/grid_stealthy_ramp.yaml", overrides);
  const resbed::AttackSpec& spec = sc.attacks.at(1);
  std::unique_ptr<resbed::Attack> attack = resbed::make_attack(spec, resbed::AttackContext{sc.step, sc.duration, sc.seed});
  resbed::LinkSample sample;
  sample.link = spec.links.at(0);
  sample.channel = 0;
  uint32_t k = 12000;  // active from t = 12 s
  int altered = 0;
  for (auto _ : state) {
    sample.step = sample.delivery_step = k;
    sample.time = k * sc.step;
    sample.values = {0.5, 0.25};
    altered += attack->apply(sample) == resbed::Action::kAlter;
    if (++k == 30000) k = 12000;
  }
  benchmark::DoNotOptimize(altered);
  state.SetLabel(spec.kind);
}

void cpp_fdi_ramp(benchmark::State& state) {
  attack_sample(state, {"attacks[1]={name: ramp, kind: fdi, links: [\"measurement:plant->1\"], from: 12, "
                        "signal: \"min(0.05*(t-12), 0.5)\"}"});
}
void python_ramp(benchmark::State& state) { attack_sample(state, {}); }

BENCHMARK(cpp_luenberger)->Unit(benchmark::kMicrosecond);
BENCHMARK(python_luenberger)->Unit(benchmark::kMicrosecond);
BENCHMARK(python_binding_only)->Unit(benchmark::kMicrosecond);
BENCHMARK(cpp_fdi_ramp)->Unit(benchmark::kMicrosecond);
BENCHMARK(python_ramp)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
