// ch6_inprocess: thesis §6.5 closed loop in one process (containment_harness.hpp)
// for one named variant; prints a JSON summary, optionally writes a CSV trace.
//
//   ch6_inprocess --variant nominal [--duration 60] [--step 1e-3]
//                 [--rtol 1e-8 --atol 1e-10] [--leader-start zero|steady]
//                 [--trace out.csv --trace-every 10] [--json out.json]
//
// Variants: nominal (faults of §6.5, events, Nussbaum), no_faults,
// continuous (every agent transmits every step), fixed_plus (H_j replaced by
// +1, faults), fixed_plus_no_faults, fixed_minus (H_j replaced by −1, the
// pre-fault direction of (6.77), faults), fixed_minus_no_faults, double_reversal (§6.5 faults, but
// follower 2's faults replaced by δ̄_{2,1} = δ̄_{2,2} = −1 at 10 s),
// double_reversal_only (only those two faults), no_reversals (§6.5 faults
// with δ̄ > 0 only), continuous_no_faults.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "chapters/ch6/containment_harness.hpp"
#include "resbed/errors.hpp"

using namespace resbed;
using namespace resbed::ch6;

namespace {

nlohmann::json finite_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json to_json(const AgentEventStats& s) {
  return {{"agent", s.agent},
          {"transmissions", s.transmissions},
          {"continuous_equivalent", s.decisions},
          {"min_inter_event_s", finite_or_null(s.min_inter_event)},
          {"iota_estimated", s.iota_estimate},
          {"inter_event_bound_estimated_s", finite_or_null(s.bound)},
          {"max_psi_rate", s.max_psi_rate}};
}

HarnessConfig variant_config(const std::string& v) {
  HarnessConfig c;
  if (v == "nominal") return c;
  if (v == "no_faults") {
    c.faults = ActuatorFaultSchedule();
    return c;
  }
  if (v == "continuous") {
    c.follower.communication = EventTrigger::Mode::kContinuous;
    c.leader_communication = EventTrigger::Mode::kContinuous;
    return c;
  }
  if (v == "fixed_plus" || v == "fixed_plus_no_faults" || v == "fixed_minus" || v == "fixed_minus_no_faults") {
    c.follower.gain_mode = GainMode::kFixedSign;
    c.follower.fixed_sign = Eigen::VectorXd::Constant(2, v.rfind("fixed_minus", 0) == 0 ? -1.0 : 1.0);
    if (v.ends_with("_no_faults")) c.faults = ActuatorFaultSchedule();
    return c;
  }
  if (v == "continuous_no_faults") {
    c.follower.communication = EventTrigger::Mode::kContinuous;
    c.leader_communication = EventTrigger::Mode::kContinuous;
    c.faults = ActuatorFaultSchedule();
    return c;
  }
  if (v == "no_reversals") {  // §6.5 faults without the two reverse ones (δ̄_{1,1}, δ̄_{3,1} = −1)
    std::vector<ActuatorFault> f;
    const ActuatorFaultSchedule thesis = ActuatorFaultSchedule::thesis_section_6_5();
    for (const auto& fault : thesis.faults())
      if (fault.factor > 0) f.push_back(fault);
    c.faults = ActuatorFaultSchedule(f);
    return c;
  }
  if (v == "double_reversal_only") {  // only follower 2, both actuators reversed at 10 s
    c.faults = ActuatorFaultSchedule({{2, 1, 10.0, -1.0}, {2, 2, 10.0, -1.0}});
    return c;
  }
  if (v == "double_reversal") {
    std::vector<ActuatorFault> f;
    const ActuatorFaultSchedule thesis = ActuatorFaultSchedule::thesis_section_6_5();
    for (const auto& fault : thesis.faults())
      if (fault.agent != 2) f.push_back(fault);
    f.push_back({2, 1, 10.0, -1.0});
    f.push_back({2, 2, 10.0, -1.0});
    c.faults = ActuatorFaultSchedule(f);
    return c;
  }
  throw Error("unknown variant '" + v + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"thesis §6.5 closed loop in one process"};
  std::string variant = "nominal", trace_path, json_path, leader_start = "zero";
  double duration = 60.0, step = 1e-3, rtol = -1, atol = -1, sigma = -1;
  int trace_every = 10, max_steps = -1;
  bool continuous_control = false;
  app.add_option("--variant", variant);
  app.add_option("--duration", duration);
  app.add_option("--step", step);
  app.add_option("--sigma", sigma, "σ of every agent (default 1, §6.5)");
  app.add_option("--rtol", rtol, "controller CVODE rtol (default: the library's)");
  app.add_option("--atol", atol, "controller CVODE atol");
  app.add_option("--max-steps", max_steps, "controller CVODE internal steps per sample interval");
  app.add_option("--leader-start", leader_start)->check(CLI::IsMember({"zero", "steady"}));
  app.add_option("--trace", trace_path);
  app.add_option("--trace-every", trace_every);
  app.add_option("--json", json_path);
  app.add_flag("--continuous-control", continuous_control,
               "reference: plant and controllers as one ODE (u continuous), not the sampled-data scheme");
  CLI11_PARSE(app, argc, argv);
  try {
    HarnessConfig c = variant_config(variant);
    c.duration = duration;
    c.step = step;
    if (rtol > 0) c.follower.integrator.rtol = rtol;
    if (atol > 0) c.follower.integrator.atol = atol;
    if (max_steps > 0) c.follower.integrator.max_num_steps = max_steps;
    if (sigma > 0) c.follower.sigma = sigma;
    c.leader_start = leader_start == "steady" ? LeaderStart::kSteadyState : LeaderStart::kZero;
    c.trace_every = trace_path.empty() ? 0 : trace_every;
    c.continuous_control = continuous_control;
    const auto wall0 = std::chrono::steady_clock::now();
    const HarnessResult r = run_containment(c);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    nlohmann::json out = {{"variant", variant},
                          {"duration_s", duration},
                          {"step_s", step},
                          {"sigma", c.follower.sigma},
                          {"controller_rtol", c.follower.integrator.rtol},
                          {"controller_atol", c.follower.integrator.atol},
                          {"leader_start", leader_start},
                          {"continuous_control", continuous_control},
                          {"completed", r.completed},
                          {"failure", r.failure},
                          {"t_end_s", r.t_end},
                          {"wall_s", wall}};
    for (const auto& f : r.followers)
      out["followers"].push_back({{"events", to_json(f.events)},
                                  {"containment_error_tail", f.containment_error_tail},
                                  {"containment_error_final", f.containment_error_final},
                                  {"in_hull_fraction_tail", f.in_hull_fraction_tail},
                                  {"hull_distance_tail", f.hull_distance_tail},
                                  {"last_outside_time_s", f.last_outside_time},
                                  {"filter_error_tail", f.filter_error_tail},
                                  {"tracking_error_tail", f.tracking_error_tail},
                                  {"max_abs_u", f.max_abs_u},
                                  {"beta_max", f.beta_max},
                                  {"max_abs_gain", f.max_abs_gain},
                                  {"max_abs_y", f.max_abs_y},
                                  {"max_abs_ydot", f.max_abs_ydot},
                                  {"max_abs_controller_state", f.max_abs_controller_state},
                                  {"max_alpha_gradient", f.max_alpha_gradient},
                                  {"max_step2_rate_per_s", f.max_step2_rate},
                                  {"max_phi_hat", f.max_phi_hat}});
    for (const auto& l : r.leaders) out["leaders"].push_back(to_json(l));
    const std::string text = out.dump(2);
    std::cout << text << "\n";
    if (!json_path.empty()) std::ofstream(json_path) << text << "\n";
    if (!trace_path.empty()) {
      std::ofstream csv(trace_path);
      csv.precision(10);
      for (size_t k = 0; k < r.trace_columns.size(); ++k) csv << (k ? "," : "") << r.trace_columns[k];
      csv << "\n";
      for (const auto& row : r.trace) {
        for (size_t k = 0; k < row.size(); ++k) csv << (k ? "," : "") << row[k];
        csv << "\n";
      }
    }
    return r.completed ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "ch6_inprocess: " << e.what() << "\n";
    return 1;
  }
}
