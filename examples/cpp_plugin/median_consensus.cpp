/// @file median_consensus.cpp
#include <algorithm>
#include <vector>

#include "example_kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed::example {

MedianConsensus::MedianConsensus(const MedianConsensusSpec& spec, const AgentSetup& setup)
    : SampledAgent(setup, -1, "median_consensus of agent " + std::to_string(setup.id)), gain_(spec.gain) {
  z_ = spec.z0.size() > 0 ? spec.z0 : Eigen::VectorXd::Zero(measurement_size());
  require(z_.size() == measurement_size(), "z0 needs one entry per measurement entry");
}

void MedianConsensus::on_sample(uint32_t, double) {
  if (!has_measurement()) return;
  Eigen::VectorXd target(z_.size());
  std::vector<double> values;
  for (Eigen::Index e = 0; e < z_.size(); ++e) {
    values.assign(1, measurement()(e));
    for (const auto& [j, n] : neighbours())
      if (n.value && n.value->size() == z_.size()) values.push_back((*n.value)(e));
    std::sort(values.begin(), values.end());
    const std::size_t m = values.size();
    target(e) = m % 2 == 1 ? values[m / 2] : 0.5 * (values[m / 2 - 1] + values[m / 2]);
  }
  z_ += gain_ * (target - z_);
}

void register_median_consensus(resbed::Registry& registry) {
  AgentKind<MedianConsensusSpec> kind;
  kind.name = "median_consensus";
  kind.summary = "z_i <- z_i + gain (median{y_i, z_j} - z_i): resilient consensus on a common measurement";
  kind.fields = [](spec::Archive& a, MedianConsensusSpec& s, const AgentParseContext& ctx) {
    a.visit("gain", s.gain, spec::field("the step towards the median, in (0, 1]").greater_than(0.0).at_most(1.0));
    a.visit("z0", s.z0, spec::field("z_i(0) (default zeros)").entries(ctx.measurement_size(), "m_i").omit_if(s.z0.size() == 0));
  };
  kind.estimates_plant_state = false;
  kind.section_required = false;
  kind.record_size = [](const MedianConsensusSpec&, const AgentParseContext& ctx) { return ctx.measurement_size(); };
  kind.make = [](const MedianConsensusSpec& s, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<MedianConsensus>(s, setup);
  };
  registry.add_agent(kind);
}

}  // namespace resbed::example
