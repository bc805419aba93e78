// Google Benchmark of the LMI designs, in-process (no subprocess, no JSON export):
// build + compile + CSDP solve + verification + gain recovery of
//   * the flagship distributed Luenberger design (luenberger_decay, L fixed and L designed),
//   * Theorem 4.5.1 on the section 4.6 data (thesis W_i, and W_i designed).
// Not part of ctest. Run: build/bin/bench_lmi_design [--benchmark_repetitions=3]
// docs/performance.md (LMI design) compares it with tools/bench_lmi.py.
#include <benchmark/benchmark.h>

#include <string>

#include "resbed/lmi/event_resilient_design.hpp"
#include "resbed/lmi/luenberger_design.hpp"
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
  if (state.range(0) != 0) sc.design->design_W = true;
  const auto model = resbed::lmi::event_resilient_model(sc);
  resbed::lmi::EventResilientDesignParams p;
  p.design_W = sc.design->design_W;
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
BENCHMARK_MAIN();
