/// @file example_kinds.hpp
/// The example plugin's kinds (docs/extending.md):
///
///   agent `median_consensus`: a resilient estimate z_i of a quantity every
///     agent measures (y_i, m entries): each step
///        z_i <- z_i + gain (med{y_i, z_j : j in N_i delivered} - z_i),
///     the median taken entrywise, so one corrupted neighbour among at
///     least two honest values cannot drag it; transmits z_i every step;
///     records z_i (not the plant state);
///   attack `stealthy_ramp`: on data samples while active, y -> y + min(rate
///     (t - t0), cap), t0 the start of its first window: an injection that
///     grows slowly and stays below `cap`, a detector's threshold.
#pragma once

#include <Eigen/Dense>
#include <optional>

#include "resbed/attack.hpp"
#include "resbed/sampled_agent.hpp"

namespace resbed::example {

struct MedianConsensusSpec {
  double gain = 0.5;   ///< in (0, 1]
  Eigen::VectorXd z0;  ///< initial estimate (empty: zeros of the measurement's size)
};

class MedianConsensus final : public SampledAgent {
 public:
  MedianConsensus(const MedianConsensusSpec& spec, const AgentSetup& setup);
  void advance(uint32_t) override {}
  std::optional<Eigen::VectorXd> transmission(uint32_t) override { return z_; }
  const Eigen::VectorXd& record() const override { return z_; }

 private:
  void on_sample(uint32_t k, double t) override;
  double gain_;
  Eigen::VectorXd z_;
};

struct StealthyRampSpec {
  double rate = 1.0;  ///< growth [unit/s]
  double cap = 1.0;   ///< the injection never exceeds it (> 0)
};

class StealthyRamp final : public Attack {
 public:
  StealthyRamp(const StealthyRampSpec& spec, const AttackSetup& setup);
  std::string kind() const override { return "stealthy_ramp"; }
  Action apply(LinkSample& sample) override;
  std::vector<std::pair<double, double>> active_windows() const override;

 private:
  StealthyRampSpec spec_;
  AttackSetup setup_;
  double t0_ = 0.0;
};

}  // namespace resbed::example

namespace resbed {
class Registry;
namespace example {
void register_median_consensus(resbed::Registry& registry);
void register_stealthy_ramp(resbed::Registry& registry);
}  // namespace example
}  // namespace resbed
