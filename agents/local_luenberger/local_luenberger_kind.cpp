/// @file local_luenberger_kind.cpp
/// Agent kind `local_luenberger` (local_luenberger_estimator.hpp): its field
/// list, the checks across the plant and the graph, record size and factory.
#include "agents/local_luenberger/local_luenberger_estimator.hpp"
#include "agents/reference_kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

using spec::Archive;
using spec::field;

void local_luenberger_fields(Archive& a, LocalLuenbergerSpec& s, const AgentParseContext& ctx) {
  const LinearExosystemSpec& lin = ctx.plant<LinearExosystemSpec>("linear_exosystem");
  const int nx = lin.state_size(), N = ctx.agent_count(), id = ctx.id;
  const bool checking = a.reading() && !ctx.listing;
  // The partition and the plant it needs, checked before the keys whose shapes follow from it.
  a.check(!checking || (N >= 1 && nx % N == 0), "",
          "n_x = " + std::to_string(nx) + " is not a multiple of N = " + std::to_string(N) +
              " agents (agent i owns states (i-1) n_x/N + 1 .. i n_x/N)");
  a.check(!checking || lin.disturbance_size() == 0, "",
          "the local scheme has no disturbance model; the plant has n_d = " + std::to_string(lin.disturbance_size()));
  const int nb = N >= 1 ? nx / N : nx;
  if (checking) {
    const Eigen::Index own = static_cast<Eigen::Index>(id - 1) * nb;
    for (const SensorSpec& sensor : lin.sensors)
      if (sensor.agent == id)
        for (const ChannelSpec& c : sensor.channels) {
          Eigen::MatrixXd outside = c.C;
          if (outside.cols() >= own + nb) outside.middleCols(own, nb).setZero();
          a.check(outside.isZero(0.0), "",
                  "agent " + std::to_string(id) + "'s sensor reads states outside its own block " +
                      std::to_string(own + 1) + ".." + std::to_string(own + nb));
        }
    const Eigen::MatrixXd& adj = ctx.scenario.topology.adjacency;
    for (int j = 1; j <= N; ++j)
      if (j != id && adj(id - 1, j - 1) <= 0.0)
        a.check(lin.A.block(own, static_cast<Eigen::Index>(j - 1) * nb, nb, nb).isZero(0.0), "",
                "plant.A couples agent " + std::to_string(id) + "'s block to agent " + std::to_string(j) +
                    "'s, which is not a neighbour (a_" + std::to_string(id) + std::to_string(j) +
                    " = 0): the local scheme would ignore that coupling");
  }
  const int m = ctx.measurement_size();
  const std::string nwhat = "n_b = n_x / N = " + std::to_string(nb);
  a.visit("L", s.L,
          field("L_i, the gain on the own measurement y_i")
              .required()
              .gain_key()
              .shape(nb, m, "n_b x m_i with " + nwhat + ", m_i = " + std::to_string(m) + " sensor rows"));
  if (a.reading()) s.z0 = Eigen::VectorXd::Zero(nb);
  a.visit("z0", s.z0, field("the initial estimate of the own block (default zero)").entries(nb, nwhat));
}

int local_luenberger_record_size(const LocalLuenbergerSpec&, const AgentParseContext& ctx) {
  return LocalLuenbergerEstimator::block_size(ctx.plant<LinearExosystemSpec>("linear_exosystem"));
}

}  // namespace

void register_local_luenberger(Registry& registry) {
  AgentKind<LocalLuenbergerSpec> kind;
  kind.name = "local_luenberger";
  kind.summary =
      "partitioned Luenberger estimator of the own block: xhat_i' = A_ii xhat_i + sum_j A_ij xhat_j + "
      "L_i (y_i - C_i xhat_i), transmitting every step";
  kind.fields = local_luenberger_fields;
  // record() is the own block x_i, not the first n_x entries of the plant state.
  kind.estimates_plant_state = false;
  kind.record_size = local_luenberger_record_size;
  kind.make = [](const LocalLuenbergerSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<LocalLuenbergerEstimator>(setup.plant<LinearExosystemSpec>(), spec, setup);
  };
  registry.add_agent(std::move(kind));
}

}  // namespace resbed
