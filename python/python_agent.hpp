/// @file python_agent.hpp
/// Agent kind `python`: an agent algorithm written as a Python class, run by
/// the interpreter embedded in the process (embedded_python.hpp), wrapped as
/// a SampledAgent so that the shells, the traces and the summary treat it as
/// any other kind. docs/extending.md ("The Python route") is the user's page.
///
/// The class (module `module`, class `class` of the spec):
///
///   class MyAgent:
///       recorded = ["xhat1", "xhat2"]          # or a function recorded(plant, params) -> names
///       def __init__(self, setup, params): ... # once: python_objects.hpp's setup, the spec's params
///       def step(self, inputs): ...            # every step k
///           return {"record": r,               # len(recorded) values at t_k (required)
///                   "message": z,              # sent to the out-neighbours (optional; None: nothing)
///                   "actuation": {c: u}}       # u_k of declared input channels (optional)
///
/// `inputs` (one object, its attributes replaced every step; the arrays are
/// new every step and the class may keep them):
///   k, t                   the step and t_k = k h
///   measurement            the held stacked measurement y_i (numpy), None
///                          before every channel was delivered once
///   measured               [channel delivered in this step, ...] (bools)
///   neighbours             {j: the last value delivered from j (numpy)} for
///                          the in-neighbours heard from at least once
///   fresh                  {j: delivered in this step} for the same j
///   acknowledged           [(sent_step, acknowledged), ...]: the outcomes of
///                          the own transmissions whose round trip ended now
///
/// One call per step makes every decision of t_k and computes the message
/// sent after t_k (the value at t_{k+1} for a transmitting estimator): the
/// shell's record(), actuation(), advance() and transmission() read what it
/// returned. A Python exception ends the run (exit 1) with the agent, the
/// exception and the file:line where it was raised.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "python/embedded_python.hpp"
#include "python/python_agent_spec.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed {

class PythonAgent final : public SampledAgent {
 public:
  PythonAgent(const PythonAgentSpec& spec, const AgentSetup& setup);
  ~PythonAgent() override;

  const Eigen::VectorXd& record() const override { return record_; }
  void advance(uint32_t) override {}
  std::optional<Eigen::VectorXd> transmission(uint32_t) override;

 private:
  void on_outcome(const TransmissionOutcome& outcome) override { outcomes_.push_back(outcome); }
  void on_sample(uint32_t k, double t) override;
  std::vector<ActuationOutput> driven_actuation() const override { return actuation_; }

  /// Stores step()'s result; resbed::Error naming the agent if it is malformed.
  void take_result(const python::py::handle result);
  [[noreturn]] void fail(const std::string& what) const;
  /// Drops every Python object it holds (under the GIL).
  void release_python();

  std::string class_name_;  ///< "module.Class"
  std::vector<std::string> recorded_;
  std::vector<ActuationSpec> declared_;
  /// Made in the constructor, under the GIL (a py::dict member would make its dict before).
  python::py::object instance_, step_, inputs_, neighbours_, fresh_, measured_;

  Eigen::VectorXd record_;
  std::optional<Eigen::VectorXd> message_;
  std::vector<ActuationOutput> actuation_;
  std::vector<TransmissionOutcome> outcomes_;
};

}  // namespace resbed
