// Google Benchmark of the LMI designs, in-process (no subprocess, no JSON export):
// build + compile + CSDP solve + verification + gain recovery of
//   * the flagship distributed Luenberger design (luenberger_decay, L fixed and L designed),
//   * Theorem 4.5.1 on the section 4.6 data (thesis W_i, and W_i designed).
// Not part of ctest. Run: build/bin/bench_lmi_design [--benchmark_repetitions=3]
// docs/performance.md (LMI design) compares it with tools/bench_lmi.py.
#include <benchmark/benchmark.h>

#include <string>

#include "chapters/all.hpp"
#include "chapters/ch1/network_model.hpp"
#include "chapters/ch4/event_resilient_design_kind.hpp"
#include "resbed/scenario.hpp"

namespace {

const resbed::Scenario& flagship() {
  static const resbed::Scenario sc = resbed::load_scenario(std::string(RESBED_SOURCE_DIR) + "/scenarios/grid_luenberger.yaml");
  return sc;
}

const resbed::Scenario& ch4() {
  static const resbed::Scenario sc =
      resbed::load_scenario(std::string(RESBED_SOURCE_DIR) + "/chapters/ch4/tests/fixtures/good/ch4_grid_design.yaml");
  return sc;
}

void luenberger(benchmark::State& state) {
  const auto model = resbed::lmi::network_model(flagship());
  resbed::lmi::LuenbergerDesignParams p;
  p.design_L = state.range(0) != 0;
  if (p.design_L) p.decay = 1.0;  // as in tools/lmi_crosscheck.py
  double solver = 0.0, kappa = 0.0;
  bool ok = true;
  for (auto _ : state) {
    const auto d = resbed::lmi::design_luenberger(model, p);
    ok = ok && d.ok();
    solver += d.solution.seconds;
    kappa = d.solution.objective;
  }
  if (!ok) state.SkipWithError("design not ok");
  state.counters["csdp_s"] = benchmark::Counter(solver / static_cast<double>(state.iterations()));
  state.counters["kappa"] = benchmark::Counter(kappa);
}

void event_resilient(benchmark::State& state) {
  resbed::Scenario sc = ch4();
  resbed::EventResilientDesignSpec& spec = sc.design->spec.as_mut<resbed::EventResilientDesignSpec>();
  if (state.range(0) != 0) spec.params.design_W = true;
  const auto model = resbed::lmi::event_resilient_model(sc);
  resbed::lmi::EventResilientDesignParams p;
  p.design_W = spec.params.design_W;
  double solver = 0.0, kappa = 0.0;
  bool ok = true;
  for (auto _ : state) {
    const auto d = resbed::lmi::design_event_resilient(model, p);
    ok = ok && d.ok();
    solver += d.solution.seconds;
    kappa = d.kappa;
  }
  if (!ok) state.SkipWithError("design not ok");
  state.counters["csdp_s"] = benchmark::Counter(solver / static_cast<double>(state.iterations()));
  state.counters["kappa"] = benchmark::Counter(kappa);
}

}  // namespace

BENCHMARK(luenberger)->ArgName("design_L")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(event_resilient)->ArgName("design_W")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(3);
int main(int argc, char** argv) {
  resbed::chapters::register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
