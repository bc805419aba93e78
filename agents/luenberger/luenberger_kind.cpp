/// @file luenberger_kind.cpp
/// Agent kind `luenberger` (luenberger_estimator.hpp): its field list,
/// record size and factory.
#include "agents/luenberger/luenberger_estimator.hpp"
#include "agents/reference_kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

using spec::Archive;
using spec::field;

void luenberger_fields(Archive& a, LuenbergerSpec& s, const AgentParseContext& ctx) {
  const LinearExosystemSpec& lin = ctx.plant<LinearExosystemSpec>("linear_exosystem");
  const int nx = lin.state_size(), nd = lin.disturbance_size();
  a.visit("augmented", s.augmented, field("estimate z = [x; d] (true) or x alone"));
  const int n = s.augmented ? nx + nd : nx;
  const int m = ctx.measurement_size();
  const std::string nwhat = s.augmented ? "n = n_x + n_d = " + std::to_string(n) : "n = n_x = " + std::to_string(n);
  a.visit("K", s.K,
          field("K_i, the gain on the own measurement")
              .designed()
              .shape(n, m, "n x m_i with " + nwhat + ", m_i = " + std::to_string(m) + " sensor rows"));
  a.visit("L", s.L, field("L_ij = L for every neighbour j").required().gain_key().shape(n, n, "n x n with " + nwhat));
  const Eigen::MatrixXd& adj = ctx.scenario.topology.adjacency;
  const int N = ctx.agent_count(), id = ctx.id;
  a.visit_keyed("L_per_neighbour", s.L_per_neighbour, [&](Archive& a, Eigen::MatrixXd& L, int j) {
    a.check(j >= 1 && j <= N, "", "neighbour id must be in 1.." + std::to_string(N) + ", got " + std::to_string(j));
    a.check(j < 1 || j > N || adj(id - 1, j - 1) > 0.0, "",
            "agent " + std::to_string(j) + " is not a neighbour of agent " + std::to_string(id) + " (a_" +
                std::to_string(id) + std::to_string(j) + " = 0)");
    a.visit("", L, field("L_ij of neighbour j").shape(n, n, "n x n with " + nwhat));
  }, field("{neighbour id j: L_ij}: per-neighbour overrides of L"));
  if (a.reading()) s.z0 = Eigen::VectorXd::Zero(n);
  a.visit("z0", s.z0, field("the initial estimate (default zero)").entries(n, nwhat));
}

int luenberger_record_size(const LuenbergerSpec& s, const AgentParseContext& ctx) {
  return LuenbergerEstimator::model_size(ctx.plant<LinearExosystemSpec>("linear_exosystem"), s);
}

}  // namespace

void register_luenberger(Registry& registry) {
  AgentKind<LuenbergerSpec> kind;
  kind.name = "luenberger";
  kind.summary = "distributed Luenberger estimator (1.3) on [x; d] or x, transmitting every step";
  kind.fields = luenberger_fields;
  kind.is_default = true;
  kind.record_size = luenberger_record_size;
  kind.make = [](const LuenbergerSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<LuenbergerEstimator>(setup.plant<LinearExosystemSpec>(), spec, setup);
  };
  registry.add_agent(std::move(kind));
}

}  // namespace resbed
