/// @file linear_exosystem_kind.cpp
/// Plant kind `linear_exosystem` (linear_exosystem_spec.hpp): its keys,
/// parse, canonical YAML, descriptor and model.
#include <algorithm>
#include <map>

#include "plant/linear_exosystem/linear_exosystem_model.hpp"
#include "plant/reference_kinds.hpp"
#include "resbed/registry.hpp"

namespace resbed {

namespace {

using namespace spec;

LinearExosystemSpec parse(const MapReader& p, const PlantParseContext& ctx) {
  const int N = ctx.agent_count;
  LinearExosystemSpec L;
  const Node& an = p.req("A");
  L.A = matrix(an, p.path("A"));
  if (L.A.rows() == 0 || L.A.rows() != L.A.cols()) {
    fail(an, p.path("A"), "expected a square n_x x n_x matrix with n_x >= 1, got " + shape(L.A.rows(), L.A.cols()));
  }
  const Eigen::Index nx = L.A.rows();
  const Node& sn = p.req("S");
  L.S = matrix(sn, p.path("S"));
  if (L.S.rows() != L.S.cols()) fail(sn, p.path("S"), "expected a square n_d x n_d matrix, got " + shape(L.S.rows(), L.S.cols()));
  const Eigen::Index nd = L.S.rows();
  const std::string nxs = " with n_x = " + std::to_string(nx), nds = ", n_d = " + std::to_string(nd);
  L.B = matrix(p.req("B"), p.path("B"), nx, nd, "n_x x n_d" + nxs + nds);
  if (const Node* f = p.opt("F")) {
    L.F = matrix(*f, p.path("F"), nx, -1, "n_x x n_u" + nxs);
  } else {
    L.F = Eigen::MatrixXd(nx, 0);
  }
  L.x0 = vector(p.req("x0"), p.path("x0"), nx, "n_x");
  if (nd > 0 || p.has("d0")) {
    L.d0 = vector(p.req("d0"), p.path("d0"), nd, "n_d");
  } else {
    L.d0 = Eigen::VectorXd(0);
  }

  if (const Node* nn = p.opt("noise")) {
    MapReader nr(*nn, p.path("noise"), {"kind", "bound_sq"});
    if (const Node* k = nr.opt("kind")) L.noise.kind = nonempty_text(*k, nr.path("kind"));
    if (L.noise.kind != "none" && L.noise.kind != "uniform_ball") {
      fail(nr.req("kind"), nr.path("kind"), "unknown noise kind '" + L.noise.kind + "' (expected none or uniform_ball)");
    }
    if (L.noise.kind == "uniform_ball") {
      L.noise.bound_sq = non_negative(nr.req("bound_sq"), nr.path("bound_sq"));
      if (nd == 0) fail(nr.req("kind"), nr.path("kind"), "uniform_ball noise acts on d, but n_d = 0");
    } else if (const Node* b = nr.opt("bound_sq")) {
      L.noise.bound_sq = non_negative(*b, nr.path("bound_sq"));
      if (L.noise.bound_sq != 0.0) fail(*b, nr.path("bound_sq"), "has no effect with kind: none (set kind: uniform_ball)");
    }
  }


  const Node& sl = seq(p.req("sensors"), p.path("sensors"));
  if (static_cast<int>(sl.items.size()) != N) {
    fail(sl, p.path("sensors"), "expected one sensor per agent (N = " + std::to_string(N) + " from topology), got " +
                                    std::to_string(sl.items.size()));
  }
  std::map<int, size_t> seen;
  for (size_t s = 0; s < sl.items.size(); ++s) {
    const std::string sp = index(p.path("sensors"), s);
    MapReader sr(sl.items[s], sp, {"agent", "channels", "C", "D"});
    if (sl.items[s].is_null()) fail(sl.items[s], sp, "expected a map, got nothing (null)");
    SensorSpec sensor;
    const Node& an2 = sr.req("agent");
    const long long id = integer(an2, sr.path("agent"));
    if (id < 1 || id > N) fail(an2, sr.path("agent"), "agent id must be in 1.." + std::to_string(N) + ", got " + std::to_string(id));
    if (auto it = seen.find(static_cast<int>(id)); it != seen.end()) {
      fail(an2, sr.path("agent"), "duplicate sensor for agent " + std::to_string(id) + " (also plant.sensors[" + std::to_string(it->second) + "])");
    }
    seen[static_cast<int>(id)] = s;
    sensor.agent = static_cast<int>(id);
    auto read_channel = [&](const Node* c_node, const Node* d_node, const std::string& base, const Node& owner) {
      ChannelSpec ch;
      if (c_node == nullptr) fail(owner, child(base, "C"), "missing required key 'C'");
      ch.C = matrix(*c_node, child(base, "C"), -1, nx, "m x n_x" + nxs);
      if (ch.C.rows() == 0) fail(*c_node, child(base, "C"), "a channel needs at least one row");
      const Eigen::Index m = ch.C.rows();
      if (d_node != nullptr) {
        ch.D = matrix(*d_node, child(base, "D"), m, nd, "m x n_d with m = " + std::to_string(m) + " (rows of C)" + nds);
      } else {
        ch.D = Eigen::MatrixXd::Zero(m, nd);
      }
      return ch;
    };
    if (const Node* chs = sr.opt("channels")) {
      if (sr.has("C") || sr.has("D")) {
        fail(sr.has("C") ? *sr.opt("C") : *sr.opt("D"), sr.path(sr.has("C") ? "C" : "D"),
             "use either channels: [...] or the compact C/D form, not both");
      }
      seq(*chs, sr.path("channels"));
      if (chs->items.empty()) fail(*chs, sr.path("channels"), "a sensor needs at least one channel");
      for (size_t c = 0; c < chs->items.size(); ++c) {
        const std::string cp = index(sr.path("channels"), c);
        MapReader cr(chs->items[c], cp, {"C", "D"});
        sensor.channels.push_back(read_channel(cr.opt("C"), cr.opt("D"), cp, chs->items[c]));
      }
    } else {
      if (!sr.has("C")) fail(sl.items[s], sr.path("channels"), "missing required key 'channels' (or the compact form C, D)");
      sensor.channels.push_back(read_channel(sr.opt("C"), sr.opt("D"), sp, sl.items[s]));
    }
    L.sensors.push_back(std::move(sensor));
  }
  std::sort(L.sensors.begin(), L.sensors.end(), [](const SensorSpec& a, const SensorSpec& b) { return a.agent < b.agent; });
  return L;
}

void write(Writer& w, const LinearExosystemSpec& L) {
  w.matrix("A", L.A);
  w.matrix("B", L.B);
  w.matrix("S", L.S);
  w.matrix("F", L.F);
  w.vector("x0", L.x0);
  w.vector("d0", L.d0);
  w.key("noise");
  w.begin_map();
  w.text("kind", L.noise.kind);
  w.number("bound_sq", L.noise.bound_sq);
  w.end_map();
  w.key("sensors");
  w.begin_seq();
  for (const auto& s : L.sensors) {
    w.begin_map();
    w.integer("agent", s.agent);
    w.key("channels");
    w.begin_seq();
    for (const auto& c : s.channels) {
      w.begin_map();
      w.matrix("C", c.C);
      w.matrix("D", c.D);
      w.end_map();
    }
    w.end_seq();
    w.end_map();
  }
  w.end_seq();
}

PlantDescriptor describe(const LinearExosystemSpec& L) {
  PlantDescriptor d;
  for (int i = 0; i < L.state_size(); ++i) d.state_names.push_back("x" + std::to_string(i + 1));
  for (int i = 0; i < L.disturbance_size(); ++i) d.state_names.push_back("d" + std::to_string(i + 1));
  d.compared_state_size = L.state_size();
  d.input_channel_sizes.assign(static_cast<size_t>(L.input_size()), 1);
  for (const SensorSpec& s : L.sensors) {
    SensorDescriptor sd;
    sd.agent = s.agent;
    for (const ChannelSpec& c : s.channels) sd.channel_sizes.push_back(static_cast<int>(c.C.rows()));
    d.sensors.push_back(sd);
  }
  d.noise = L.noise;
  return d;
}

}  // namespace

void register_linear_exosystem(Registry& registry) {
  registry.add_plant(PlantKind<LinearExosystemSpec>{
      "linear_exosystem",
      "x' = A x + B d + F u, d' = S d + gamma, y_i = C_i x + D_i d (chapters 1, 4)",
      {"A", "B", "S", "F", "x0", "d0", "noise", "sensors"},
      parse,
      write,
      describe,
      [](const LinearExosystemSpec& spec, const PlantSetup&) { return std::make_shared<LinearExosystemModel>(spec); },
  });
}

}  // namespace resbed
