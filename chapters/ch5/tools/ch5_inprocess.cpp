/// @file ch5_inprocess_main.cpp
/// ch5_inprocess: runs the named chapter-5 cases (study_cases.hpp) in
/// process over several disturbance seeds and prints a Markdown table (the
/// in-process table of chapters/ch5/README.md), optionally one case's trace as CSV.
///   ch5_inprocess [--case NAME]... [--seeds N] [--root R] [--duration S]
///                        [--trace NAME --trace-file PATH]
/// Seed i (1..N) of the disturbance is derive_seed(R, "ch5.seed<i>").
#include <optional>
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "chapters/ch5/attack_modes.hpp"
#include "chapters/ch5/study_cases.hpp"
#include "resbed/rng.hpp"

using namespace resbed;
using namespace resbed::ch5;

namespace {

std::string fmt(double v, const char* f = "%.3g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

template <class T>
std::string joined(const std::set<T>& s) {
  std::string out;
  for (const T& v : s) out += (out.empty() ? "" : ", ") + v;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"chapter 5 in-process closed-loop runs"};
  std::vector<std::string> names;
  int seeds = 5;
  uint64_t root = 5;
  double duration = 0.0;
  std::string trace_case, trace_file;
  app.add_option("--case", names, "case name (default: all)");
  app.add_option("--seeds", seeds, "number of disturbance seeds")->check(CLI::PositiveNumber);
  app.add_option("--root", root, "root seed");
  app.add_option("--duration", duration, "override the duration [s]");
  app.add_option("--trace", trace_case, "case whose first-seed trace is written");
  std::optional<uint64_t> seed;
  app.add_option("--seed", seed, "use this disturbance seed (the scenario's root seed) instead of --seeds/--root");
  app.add_option("--trace-file", trace_file, "CSV file for --trace");
  CLI11_PARSE(app, argc, argv);

  std::vector<ClosedLoopCase> cases;
  if (names.empty()) {
    cases = study_cases();
  } else {
    for (const std::string& n : names) cases.push_back(study_case(n));
  }
  std::cout << "| case | seeds | switchings | switch times of seed 1 [s] | final mode drops | identified at [s] "
               "| max tail ‖x̃‖ | (5.25) bound | (5.24) holds | max tail \\|x1−x1d\\| | u rms [N m] | max \\|u\\| [N m] | max \\|x2\\| [rad/s] | max tail \\|r\\| / ρ |\n"
            << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (ClosedLoopCase c : cases) {
    if (duration > 0.0) c.duration = duration;
    std::set<std::string> counts, dropped, identified;
    std::string times;
    double err = 0, bound = 0, track = -1, urms = 0, umax = 0, x2max = 0, rtail = 0;
    bool mu_ok = false;
    for (int i = 1; i <= seeds; ++i) {
      c.seed = seed ? *seed : derive_seed(root, "ch5.seed" + std::to_string(i));
      c.keep_trace = (i == 1 && c.name == trace_case && !trace_file.empty());
      const ClosedLoopResult r = run_closed_loop(c);
      counts.insert(std::to_string(r.switch_count));
      dropped.insert(AttackModes::format(r.final_excluded));
      identified.insert(r.identified_at ? fmt(*r.identified_at, "%.3f") : "—");
      if (i == 1) {
        for (size_t j = 0; j < r.switch_times.size() && j < 6; ++j) times += (j ? ", " : "") + fmt(r.switch_times[j], "%.3f");
        if (r.switch_times.size() > 6) times += ", … (" + std::to_string(r.switch_times.size()) + ")";
        if (times.empty()) times = "—";
      }
      err = std::max(err, r.error_tail);
      bound = r.error_bound;
      mu_ok = r.mu_condition;
      if (r.tracking_error_tail) track = std::max(track, *r.tracking_error_tail);
      urms = std::max(urms, r.control_rms);
      x2max = std::max(x2max, r.max_abs_x2);
      umax = std::max(umax, r.max_abs_u);
      if (r.residual_floor > 0) rtail = std::max(rtail, r.residual_tail / r.residual_floor);
      if (c.keep_trace) {
        std::ofstream out(trace_file);
        out << "t,x1,x2,xhat1,xhat2,u,y_eta,x1d,psi,varpi,residual,eta,switched\n";
        out.precision(17);
        for (const TraceRow& row : r.trace)
          out << row.t << ',' << row.x1 << ',' << row.x2 << ',' << row.xhat1 << ',' << row.xhat2 << ',' << row.u << ','
              << row.y_eta << ',' << row.x1d << ',' << row.psi << ',' << row.varpi << ',' << row.residual << ','
              << row.eta << ',' << (row.switched ? 1 : 0) << '\n';
      }
    }
    std::cout << "| " << c.name << " | " << seeds << " | " << joined(counts) << " | " << times << " | "
              << joined(dropped) << " | " << joined(identified) << " | " << fmt(err) << " | " << fmt(bound) << " | "
              << (mu_ok ? "yes" : "no") << " | " << (track < 0 ? "—" : fmt(track)) << " | " << fmt(urms) << " | "
              << fmt(umax) << " | " << fmt(x2max) << " | " << (rtail > 0 ? fmt(rtail) : "—") << " |" << std::endl;
  }
  return 0;
}
