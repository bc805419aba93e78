#include "agents/agent_estimator.hpp"

#include "agents/ch3_agent_model.hpp"
#include "agents/event_resilient_estimator.hpp"
#include "agents/hinf_baseline_estimator.hpp"
#include "agents/luenberger_estimator.hpp"
#include "agents/three_stage_estimator.hpp"
#include "resbed/errors.hpp"
#include "resbed/graph.hpp"

namespace resbed {

std::unique_ptr<AgentEstimator> make_estimator(const Scenario& scenario, int agent_id) {
  const AgentSpec& spec = scenario.agents.at(static_cast<std::size_t>(agent_id - 1));
  const auto weights = graph::in_neighbour_weights(scenario.topology.adjacency, agent_id);
  if (spec.estimator == "luenberger")
    return std::make_unique<LuenbergerEstimator>(scenario.plant.linear, agent_id, spec.luenberger, weights,
                                                 scenario.step);
  if (spec.estimator == "event_resilient")
    return std::make_unique<EventResilientEstimator>(scenario.plant.linear, agent_id, spec.event_resilient,
                                                     weights, scenario.step);
  if (spec.estimator == "three_stage")  // chapter 3
    return std::make_unique<ThreeStageEstimator>(ch3_agent_model(scenario, agent_id), spec.three_stage, weights,
                                                 scenario.step);
  if (spec.estimator == "hinf_baseline")
    return std::make_unique<HinfBaselineEstimator>(ch3_agent_model(scenario, agent_id), spec.hinf_baseline, weights,
                                                   scenario.step);
  throw Error("agent " + std::to_string(agent_id) + ": unknown estimator '" + spec.estimator + "'");
}

}  // namespace resbed
