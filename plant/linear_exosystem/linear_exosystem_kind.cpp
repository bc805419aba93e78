/// @file linear_exosystem_kind.cpp
/// Plant kind `linear_exosystem` (linear_exosystem_spec.hpp): its field
/// list, descriptor and model.
#include "plant/linear_exosystem/linear_exosystem_model.hpp"
#include "plant/reference_kinds.hpp"
#include "resbed/registry.hpp"
#include "resbed/spec/per_agent_list.hpp"

namespace resbed {

namespace {

using spec::Archive;
using spec::field;

/// One channel y = C x + D d: C has m >= 1 rows, D (default zero) is m x n_d.
/// `compact`: C and D written beside the sensor's `agent` (its one channel),
/// an alternative spelling of channels: [{C, D}]; `used`: they were written.
void channel_fields(Archive& a, ChannelSpec& c, Eigen::Index nx, Eigen::Index nd, bool compact, bool used) {
  const std::string nxs = " with n_x = " + std::to_string(nx), nds = ", n_d = " + std::to_string(nd);
  auto form = [&](const std::string& doc) {
    return compact ? field("compact form of one channel (instead of channels): " + doc).alternative_spelling()
                   : field(doc);
  };
  spec::FieldOptions c_options = form("C_i of y_i = C_i x + D_i d").shape(-1, nx, "m x n_x" + nxs);
  if (!compact) c_options.required();  // the compact form is read when C is written
  a.visit("C", c.C, c_options);
  a.check(!used || c.C.rows() > 0, "C", "a channel needs at least one row");
  const Eigen::Index m = c.C.rows();
  if (a.reading()) c.D = Eigen::MatrixXd::Zero(m, nd);
  a.visit("D", c.D, form("D_i (default zero)").shape(m, nd, "m x n_d with m = " + std::to_string(m) + " (rows of C)" + nds));
}

/// The sensor of one agent: `channels: [{C, D}, ...]`, or the compact form
/// `C, D` of one channel (read, and written back as channels).
void sensor_fields(Archive& a, SensorSpec& s, Eigen::Index nx, Eigen::Index nd) {
  const bool compact = a.present("C");
  a.check(!(a.present("channels") && (compact || a.present("D"))), compact ? "C" : "D",
          "use either channels: [...] or the compact C/D form, not both");
  a.check(compact || a.present("channels"), "channels", "missing required key 'channels' (or the compact form C, D)");
  a.visit_list("channels", s.channels,
               [&](Archive& a, ChannelSpec& c, std::size_t) { channel_fields(a, c, nx, nd, false, true); },
               field("the sensor's channels, each a vector y = C x + D d"));
  a.check(compact || !s.channels.empty(), "channels", "a sensor needs at least one channel");
  ChannelSpec one;
  if (a.reading() && !compact) return;  // the compact keys are absent (checked above)
  channel_fields(a, one, nx, nd, true, compact);
  if (a.reading()) s.channels = {one};
}

void exosystem_fields(Archive& a, LinearExosystemSpec& L, const PlantParseContext& ctx) {
  a.visit("A", L.A, field("A: x' = A x + B d + F u").required());
  a.check(L.A.rows() > 0 && L.A.rows() == L.A.cols(), "A",
          "expected a square n_x x n_x matrix with n_x >= 1, got " + spec::shape(L.A.rows(), L.A.cols()));
  const Eigen::Index nx = L.A.rows();
  a.visit("S", L.S, field("S: d' = S d + gamma (the exosystem; [] for none)").required());
  a.check(L.S.rows() == L.S.cols(), "S", "expected a square n_d x n_d matrix, got " + spec::shape(L.S.rows(), L.S.cols()));
  const Eigen::Index nd = L.S.rows();
  const std::string nxs = " with n_x = " + std::to_string(nx), nds = ", n_d = " + std::to_string(nd);
  a.visit("B", L.B, field("B").required().shape(nx, nd, "n_x x n_d" + nxs + nds));
  if (a.reading()) L.F = Eigen::MatrixXd(nx, 0);
  a.visit("F", L.F, field("F: the input channels' matrix (default: no inputs)").shape(nx, -1, "n_x x n_u" + nxs));
  a.visit("x0", L.x0, field("x(0)").required().entries(nx, "n_x"));
  if (a.reading()) L.d0 = Eigen::VectorXd(0);
  a.visit("d0", L.d0, (nd > 0 ? field("d(0)").required() : field("d(0)")).entries(nd, "n_d"));
  a.visit_map("noise", L.noise, [&](Archive& a, NoiseSpec& n) {
    a.visit("kind", n.kind, kNoiseKinds, field("gamma: none, or uniform in the ball ||gamma||^2 <= bound_sq"));
    const bool ball = n.kind == NoiseSpec::Kind::kUniformBall;
    a.check(!ball || nd > 0, "kind", "uniform_ball noise acts on d, but n_d = 0");
    a.visit("bound_sq", n.bound_sq, (ball ? field("gamma_m^2").required() : field("gamma_m^2")).non_negative());
    a.check(ball || n.bound_sq == 0.0, "bound_sq", "has no effect with kind: none (set kind: uniform_ball)");
  }, field("process noise gamma of the exosystem"));
  spec::visit_per_agent(a, "sensors", L.sensors, ctx.agent_count, "sensor",
                        [&](Archive& a, SensorSpec& s) { sensor_fields(a, s, nx, nd); },
                        field("one sensor per agent"));
}

PlantDescriptor exosystem_describe(const LinearExosystemSpec& L) {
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
  PlantKind<LinearExosystemSpec> kind;
  kind.name = "linear_exosystem";
  kind.summary = "x' = A x + B d + F u, d' = S d + gamma, y_i = C_i x + D_i d (chapters 1, 4)";
  kind.fields = exosystem_fields;
  kind.describe = exosystem_describe;
  kind.make_model = [](const LinearExosystemSpec& spec, const PlantSetup&) {
    return std::make_shared<LinearExosystemModel>(spec);
  };
  registry.add_plant(std::move(kind));
}

}  // namespace resbed
