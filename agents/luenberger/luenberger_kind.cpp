/// @file luenberger_kind.cpp
/// Agent kind `luenberger` (luenberger_estimator.hpp): section keys, parse,
/// canonical YAML, record size and factory.
#include "agents/luenberger/luenberger_estimator.hpp"
#include "agents/reference_kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

using namespace spec;

LuenbergerSpec parse(const MapReader& lr, const AgentParseContext& ctx) {
  const LinearExosystemSpec& lin = ctx.plant<LinearExosystemSpec>("linear_exosystem");
  const int nx = lin.state_size(), nd = lin.disturbance_size();
  const Eigen::MatrixXd& adj = ctx.scenario.topology.adjacency;
  const int id = ctx.id;
  const bool gains_optional = ctx.gains_optional;
  const int N = static_cast<int>(adj.rows());
  LuenbergerSpec est;
  est.augmented = lr.boolean_or("augmented", est.augmented);
      const int n = est.augmented ? nx + nd : nx;
      const int m = ctx.measurement_size();
      const std::string nwhat = est.augmented ? "n = n_x + n_d = " + std::to_string(n) : "n = n_x = " + std::to_string(n);
      est.K = gains_optional && !lr.has("K")
                  ? Eigen::MatrixXd::Zero(n, m)
                  : matrix(lr.req("K"), lr.path("K"), n, m,
                           "n x m_i with " + nwhat + ", m_i = " + std::to_string(m) + " sensor rows");
      est.L = matrix(lr.req("L"), lr.path("L"), n, n, "n x n with " + nwhat);
      if (const Node* pn = lr.opt("L_per_neighbour")) {
        const std::string pp = lr.path("L_per_neighbour");
        if (!pn->is_map() && !pn->is_null()) fail(*pn, pp, "expected a map {neighbour id: matrix}, got " + pn->describe());
        for (size_t i = 0; i < pn->keys.size(); ++i) {
          const Node& v = pn->values[i];
          const std::string kp = child(pp, pn->keys[i]);
          Node keynode = v;
          keynode.kind = Node::Kind::kScalar;
          keynode.scalar = pn->keys[i];
          keynode.quoted = false;
          const long long j = integer(keynode, kp);
          if (j < 1 || j > N) fail(v, kp, "neighbour id must be in 1.." + std::to_string(N) + ", got " + std::to_string(j));
          if (!(adj(id - 1, j - 1) > 0.0)) {
            fail(v, kp, "agent " + std::to_string(j) + " is not a neighbour of agent " + std::to_string(id) + " (a_" +
                            std::to_string(id) + std::to_string(j) + " = 0)");
          }
          if (est.L_per_neighbour.count(static_cast<int>(j))) fail(v, kp, "duplicate neighbour " + std::to_string(j));
          est.L_per_neighbour[static_cast<int>(j)] = matrix(v, kp, n, n, "n x n with " + nwhat);
        }
      }
      if (const Node* z = lr.opt("z0")) {
        est.z0 = vector(*z, lr.path("z0"), n, nwhat);
      } else {
        est.z0 = Eigen::VectorXd::Zero(n);
      }
  return est;
}

void write(Writer& w, const LuenbergerSpec& s) {
  w.boolean("augmented", s.augmented);
  w.matrix("K", s.K);
  w.matrix("L", s.L);
  if (!s.L_per_neighbour.empty()) {
    w.key("L_per_neighbour");
    w.begin_map();
    for (const auto& [j, M] : s.L_per_neighbour) w.matrix(std::to_string(j), M);
    w.end_map();
  }
  w.vector("z0", s.z0);
}

int record_size(const LuenbergerSpec& s, const AgentParseContext& ctx) {
  return LuenbergerEstimator::model_size(ctx.plant<LinearExosystemSpec>("linear_exosystem"), s);
}

}  // namespace

void register_luenberger(Registry& registry) {
  AgentKind<LuenbergerSpec> kind;
  kind.name = "luenberger";
  kind.summary = "distributed Luenberger estimator (1.3) on [x; d] or x, transmitting every step";
  kind.keys = {"augmented", "K", "L", "L_per_neighbour", "z0"};
  kind.gain_keys = {"K", "L"};
  kind.is_default = true;
  kind.parse = parse;
  kind.write = write;
  kind.record_size = record_size;
  kind.make = [](const LuenbergerSpec& spec, const AgentSetup& setup) -> std::unique_ptr<AgentAlgorithm> {
    return std::make_unique<LuenbergerEstimator>(setup.plant<LinearExosystemSpec>(), spec, setup);
  };
  registry.add_agent(std::move(kind));
}

}  // namespace resbed
