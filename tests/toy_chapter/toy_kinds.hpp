/// @file toy_kinds.hpp
/// A toy chapter: the smallest plant kind and agent kinds that use every
/// joint of the architecture (docs/architecture.md walks through it):
///
///   plant `toy_integrators`:  x_b' = u_b for bodies b = 1..B, input channel
///       b-1 of size 1 each; body b measured (y = x_b) by agent sensed_by[b-1]
///       (0: by nobody);
///   agent `toy_tracker`:  u_k = gain (r_k - y_k), r_k the last value delivered
///       from in-neighbour `reference_from` (0 before the first), driving its
///       declared actuation channel; records [u_k, r_k]; transmits nothing;
///   agent `toy_reference` (no sensor): r(t) = value + slope t; records
///       [r(t_k)]; transmits r(t_{k+1}) every step.
///
/// Registered by the tests that use it (one line: toy::register_kinds), never
/// by the executables.
#pragma once

#include <Eigen/Dense>
#include <vector>

#include "resbed/plant_model.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed {

class Registry;

namespace toy {

struct IntegratorsSpec {
  Eigen::VectorXd x0;          ///< one entry per body
  std::vector<int> sensed_by;  ///< one agent id (or 0) per body
};

class IntegratorsModel final : public PlantModel {
 public:
  explicit IntegratorsModel(const IntegratorsSpec& spec) : spec_(spec) {}
  int state_size() const override { return static_cast<int>(spec_.x0.size()); }
  int input_size() const override { return state_size(); }
  int noise_size() const override { return 0; }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd initial_state() const override { return spec_.x0; }
  void derivatives(double, const Eigen::VectorXd&, const Eigen::VectorXd& u, const Eigen::VectorXd&,
                   Eigen::VectorXd& xdot) const override {
    xdot = u;
  }
  std::vector<int> sensor_ids() const override;
  std::vector<int> channel_sizes(int) const override { return {1}; }
  Eigen::VectorXd measure(double, const Eigen::VectorXd& x, int sensor, int channel) const override;

 private:
  IntegratorsSpec spec_;
};

struct TrackerSpec {
  double gain = 1.0;
  int reference_from = 0;  ///< in-neighbour whose value is r (0: r = 0)
};

class Tracker final : public SampledAgent {
 public:
  Tracker(const TrackerSpec& spec, const AgentSetup& setup);
  void advance(uint32_t) override {}
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return std::nullopt; }
  const Eigen::VectorXd& record() const override { return record_; }

 private:
  void on_sample(uint32_t k, double t) override;
  std::vector<ActuationOutput> driven_actuation() const override;
  TrackerSpec spec_;
  int channel_ = -1;
  Eigen::VectorXd record_ = Eigen::VectorXd::Zero(2);  ///< [u, r]
};

struct ReferenceSpec {
  double value = 0.0;
  double slope = 0.0;  ///< [1/s]
};

class Reference final : public SampledAgent {
 public:
  Reference(const ReferenceSpec& spec, const AgentSetup& setup) : SampledAgent(setup, -1, "toy reference"), spec_(spec) {}
  void advance(uint32_t k) override { record_(0) = r((k + 1) * h()); }
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return record_; }
  const Eigen::VectorXd& record() const override { return record_; }

 private:
  void on_sample(uint32_t, double t) override { record_(0) = r(t); }
  double r(double t) const { return spec_.value + spec_.slope * t; }
  ReferenceSpec spec_;
  Eigen::VectorXd record_ = Eigen::VectorXd::Zero(1);
};

/// Registers toy_integrators, toy_tracker and toy_reference.
void register_kinds(Registry& registry);

}  // namespace toy
}  // namespace resbed
