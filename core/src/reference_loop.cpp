/// @file reference_loop.cpp
#include "resbed/reference_loop.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "resbed/errors.hpp"

namespace resbed {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

/// Where an agent's pieces live in z and in the stacked inputs.
struct AgentSlot {
  int offset = 0;        ///< of s_i in z
  int size = 0;          ///< n_i
  int root_offset = 0;   ///< of its root functions in g
  int root_count = 0;
  std::vector<int> channel_sizes;  ///< its sensor's channels (empty: no sensor)
  int measurement_size = 0;
  /// Per sensor channel: the attacks (indices) on measurement:plant->i that target it.
  std::vector<std::vector<int>> channel_attacks;
  /// Per in-neighbour (order of in_neighbours): the attacks on estimate:j->i.
  std::vector<std::vector<int>> link_attacks;
  bool live = false;     ///< kContinuous: out-neighbours read message() live
};

/// One actuation channel of the plant.
struct InputSlot {
  int offset = 0, size = 0;
  int driver = -1;       ///< index of the declaring agent, -1: none (zero)
  Eigen::VectorXd nominal;
  std::vector<int> attacks;  ///< on actuation:<driver>->plant#c
};

/// Everything evaluated at one point (t, z).
struct Evaluation {
  std::vector<Eigen::VectorXd> y, y_scale;              ///< per agent
  std::vector<std::vector<HeldNeighbour>> neighbours;   ///< per agent (values as held or live)
  std::vector<std::vector<int>> neighbour_index;        ///< per agent: agent index of each neighbour entry
  std::vector<std::vector<Eigen::VectorXd>> neighbour_scale;  ///< per agent, per entry: ∂received/∂message (live)
  std::vector<LawRates> rates;
  Eigen::VectorXd u, u_scale;
};

/// The name of entry i of z = [x; s_1; ...; s_N]: the plant's state name or "agent-<id>.<name>".
std::string component_name(const ReferenceSetup& setup, Eigen::Index i) {
  const std::vector<std::string> plant = setup.plant->state_names();
  if (i < static_cast<Eigen::Index>(plant.size())) return plant[static_cast<std::size_t>(i)];
  Eigen::Index offset = static_cast<Eigen::Index>(plant.size());
  for (const ReferenceAgent& agent : setup.agents) {
    const std::vector<std::string> names = agent.law->state_names();
    const Eigen::Index n = static_cast<Eigen::Index>(names.size());
    if (i < offset + n) return "agent-" + std::to_string(agent.id) + "." + names[static_cast<std::size_t>(i - offset)];
    offset += n;
  }
  return "z_" + std::to_string(i);
}

class ClosedLoop final : public OdeSystem {
 public:
  explicit ClosedLoop(ReferenceSetup& setup) : setup_(setup), plant_(*setup.plant) {
    nx_ = plant_.state_size();
    n_ = nx_;
    int roots = 0;
    std::map<int, int> index_of;
    for (std::size_t a = 0; a < setup_.agents.size(); ++a) {
      const ReferenceAgent& agent = setup_.agents[a];
      if (!agent.law) throw Error("reference: agent " + std::to_string(agent.id) + " has no continuous law");
      if (agent.id != static_cast<int>(a) + 1) throw Error("reference: agents must be 1..N in order");
      index_of[agent.id] = static_cast<int>(a);
      AgentSlot slot;
      slot.offset = n_;
      slot.size = agent.law->state_size();
      n_ += slot.size;
      slot.root_offset = roots;
      slot.root_count = agent.law->root_count();
      roots += slot.root_count;
      const std::vector<int> sensors = plant_.sensor_ids();
      if (std::find(sensors.begin(), sensors.end(), agent.id) != sensors.end())
        slot.channel_sizes = plant_.channel_sizes(agent.id);
      for (int c : slot.channel_sizes) slot.measurement_size += c;
      slot.live = agent.law->communication() == LawCommunication::kContinuous;
      slots_.push_back(std::move(slot));
    }
    roots_ = roots;
    // Attacks per link.
    for (std::size_t a = 0; a < setup_.agents.size(); ++a) {
      const ReferenceAgent& agent = setup_.agents[a];
      AgentSlot& slot = slots_[a];
      for (std::size_t c = 0; c < slot.channel_sizes.size(); ++c)
        slot.channel_attacks.push_back(
            targeting(LinkId{LinkKind::kMeasurement, 0, agent.id, -1}, static_cast<int>(c), true));
      for (int j : agent.in_neighbours) {
        if (!index_of.count(j)) throw Error("reference: agent " + std::to_string(agent.id) + " has an unknown in-neighbour");
        const bool sender_live = slots_[static_cast<std::size_t>(index_of[j])].live;
        slot.link_attacks.push_back(targeting(LinkId{LinkKind::kEstimate, j, agent.id, -1}, -1, sender_live));
      }
      agent_index_.push_back(agent.id);
    }
    index_of_ = index_of;
    // Input channels and who drives them.
    int offset = 0;
    for (std::size_t c = 0; c < setup_.input_channel_sizes.size(); ++c) {
      InputSlot in;
      in.offset = offset;
      in.size = setup_.input_channel_sizes[c];
      in.nominal = Eigen::VectorXd::Zero(in.size);
      offset += in.size;
      inputs_.push_back(std::move(in));
    }
    if (offset != plant_.input_size()) throw Error("reference: the input channels do not add up to the plant's input");
    for (std::size_t a = 0; a < setup_.agents.size(); ++a)
      for (const ActuationSpec& act : setup_.agents[a].actuations) {
        if (act.channel < 0 || act.channel >= static_cast<int>(inputs_.size()))
          throw Error("reference: agent " + std::to_string(setup_.agents[a].id) + " declares an unknown input channel");
        InputSlot& in = inputs_[static_cast<std::size_t>(act.channel)];
        if (in.driver >= 0) throw Error("reference: input channel " + std::to_string(act.channel) + " has two drivers");
        in.driver = static_cast<int>(a);
        if (act.nominal.size() == in.size) in.nominal = act.nominal;
      }
    for (std::size_t c = 0; c < inputs_.size(); ++c)
      if (inputs_[c].driver >= 0)
        inputs_[c].attacks = targeting(
            LinkId{LinkKind::kActuation, setup_.agents[static_cast<std::size_t>(inputs_[c].driver)].id, 0,
                   static_cast<int>(c)},
            -1, true);
    held_.resize(setup_.agents.size());
    for (std::size_t a = 0; a < setup_.agents.size(); ++a)
      for (int j : setup_.agents[a].in_neighbours) held_[a].push_back({j, {}});
    active_.assign(setup_.attacks.size(), 0);
    w_ = Eigen::VectorXd::Zero(plant_.noise_size());
  }

  int size() const override { return n_; }
  std::string entry_name(int i) const override { return component_name(setup_, i); }
  int nx() const { return nx_; }
  const AgentSlot& slot(std::size_t a) const { return slots_[a]; }
  std::size_t agents() const { return slots_.size(); }

  /// Fixes the interval's mode: the attacks active at t, the noise w.
  void set_mode(double t, const Eigen::VectorXd& w) {
    for (std::size_t i = 0; i < setup_.attacks.size(); ++i) active_[i] = setup_.attacks[i]->active_at(t) ? 1 : 0;
    w_ = w;
  }
  bool active(std::size_t attack) const { return active_[attack] != 0; }

  /// The inputs of every agent at (t, z) under `mode` (interval mode, or the
  /// mode at a sample instant: active flags given).
  void inputs(double t, const Eigen::VectorXd& z, const std::vector<char>& active, Evaluation& e) const {
    const std::size_t N = slots_.size();
    e.y.resize(N);
    e.y_scale.resize(N);
    e.neighbours.resize(N);
    e.neighbour_index.resize(N);
    e.neighbour_scale.resize(N);
    const Eigen::VectorXd x = z.head(nx_);
    Eigen::VectorXd scale;
    for (std::size_t a = 0; a < N; ++a) {
      const AgentSlot& slot = slots_[a];
      const int id = setup_.agents[a].id;
      e.y[a].resize(slot.measurement_size);
      e.y_scale[a] = Eigen::VectorXd::Ones(slot.measurement_size);
      int row = 0;
      for (std::size_t c = 0; c < slot.channel_sizes.size(); ++c) {
        Eigen::VectorXd v = plant_.measure(t, x, id, static_cast<int>(c));
        Eigen::VectorXd total = Eigen::VectorXd::Ones(v.size());
        for (int k : slot.channel_attacks[c])
          if (active[static_cast<std::size_t>(k)]) {
            setup_.attacks[static_cast<std::size_t>(k)]->apply_to_signal(t, v, scale);
            total = total.cwiseProduct(scale);
          }
        e.y[a].segment(row, v.size()) = v;
        e.y_scale[a].segment(row, v.size()) = total;
        row += static_cast<int>(v.size());
      }
      e.neighbours[a].clear();
      e.neighbour_index[a].clear();
      e.neighbour_scale[a].clear();
      for (std::size_t n = 0; n < held_[a].size(); ++n) {
        const int j = held_[a][n].from;
        const std::size_t ja = static_cast<std::size_t>(index_of_.at(j));
        if (slots_[ja].live) {
          const ContinuousLaw& sender = *setup_.agents[ja].law;
          Eigen::VectorXd v = sender.message(t, z.segment(slots_[ja].offset, slots_[ja].size));
          Eigen::VectorXd total = Eigen::VectorXd::Ones(v.size());
          for (int k : slot.link_attacks[n])
            if (active[static_cast<std::size_t>(k)]) {
              setup_.attacks[static_cast<std::size_t>(k)]->apply_to_signal(t, v, scale);
              total = total.cwiseProduct(scale);
            }
          e.neighbours[a].push_back({j, std::move(v)});
          e.neighbour_scale[a].push_back(total);
        } else {
          e.neighbours[a].push_back(held_[a][n]);
          e.neighbour_scale[a].push_back(Eigen::VectorXd());
        }
        e.neighbour_index[a].push_back(static_cast<int>(ja));
      }
    }
  }

  LawInputs law_inputs(double t, std::size_t a, const Evaluation& e) const {
    LawInputs in;
    in.t = t;
    in.y = slots_[a].measurement_size > 0 ? &e.y[a] : nullptr;
    in.neighbours = &e.neighbours[a];
    return in;
  }

  /// Rates and the plant input at (t, z) in the interval mode.
  void evaluate(double t, const Eigen::VectorXd& z, Evaluation& e) const {
    inputs(t, z, active_, e);
    const std::size_t N = slots_.size();
    e.rates.resize(N);
    e.u = Eigen::VectorXd::Zero(plant_.input_size());
    e.u_scale = Eigen::VectorXd::Ones(plant_.input_size());
    for (const InputSlot& in : inputs_) e.u.segment(in.offset, in.size) = in.nominal;
    for (std::size_t a = 0; a < N; ++a) {
      const AgentSlot& slot = slots_[a];
      setup_.agents[a].law->evaluate(law_inputs(t, a, e), z.segment(slot.offset, slot.size), e.rates[a]);
      if (e.rates[a].state_rate.size() != slot.size)
        throw Error("reference: agent " + std::to_string(setup_.agents[a].id) + ": state rate of the wrong size");
      for (const ActuationOutput& out : e.rates[a].actuation) {
        const InputSlot& in = input_slot(a, out.channel);
        if (out.value.size() != in.size)
          throw Error("reference: agent " + std::to_string(setup_.agents[a].id) + ": actuation of channel " +
                      std::to_string(out.channel) + " has the wrong size");
        e.u.segment(in.offset, in.size) = out.value;
      }
    }
    Eigen::VectorXd scale;
    for (const InputSlot& in : inputs_) {
      Eigen::VectorXd v = e.u.segment(in.offset, in.size);
      Eigen::VectorXd total = Eigen::VectorXd::Ones(in.size);
      for (int k : in.attacks)
        if (active_[static_cast<std::size_t>(k)]) {
          setup_.attacks[static_cast<std::size_t>(k)]->apply_to_signal(t, v, scale);
          total = total.cwiseProduct(scale);
        }
      e.u.segment(in.offset, in.size) = v;
      e.u_scale.segment(in.offset, in.size) = total;
    }
  }

  void rhs(double t, const Eigen::VectorXd& z, Eigen::VectorXd& zdot) const override {
    Evaluation& e = scratch_;
    evaluate(t, z, e);
    Eigen::VectorXd xdot;
    plant_.derivatives(t, z.head(nx_), e.u, w_, xdot);
    zdot.head(nx_) = xdot;
    for (std::size_t a = 0; a < slots_.size(); ++a) zdot.segment(slots_[a].offset, slots_[a].size) = e.rates[a].state_rate;
  }

  bool has_jacobian() const override {
    if (!plant_.has_jacobian()) return false;
    for (const ReferenceAgent& a : setup_.agents)
      if (!a.law->has_jacobian()) return false;
    return true;
  }

  void jacobian(double t, const Eigen::VectorXd& z, const Eigen::VectorXd&, Eigen::MatrixXd& J) const override {
    Evaluation& e = scratch_;
    evaluate(t, z, e);
    const Eigen::VectorXd x = z.head(nx_);
    J.setZero(n_, n_);
    Eigen::MatrixXd dU = Eigen::MatrixXd::Zero(plant_.input_size(), n_);
    LawJacobian L;
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      const AgentSlot& slot = slots_[a];
      const int m = slot.measurement_size;
      // ∂y_a/∂x: the channels' Jacobians scaled by the sensor attacks.
      Eigen::MatrixXd Hy(m, nx_);
      int row = 0;
      for (std::size_t c = 0; c < slot.channel_sizes.size(); ++c) {
        const Eigen::MatrixXd h = plant_.measurement_jacobian(t, x, setup_.agents[a].id, static_cast<int>(c));
        Hy.middleRows(row, h.rows()) = h;
        row += static_cast<int>(h.rows());
      }
      Hy = e.y_scale[a].asDiagonal() * Hy;
      L.state_rate.resize(0, 0);
      L.actuation.resize(0, 0);
      setup_.agents[a].law->jacobian(law_inputs(t, a, e), z.segment(slot.offset, slot.size), L);
      int inputs_width = m + slot.size;
      for (const HeldNeighbour& nb : e.neighbours[a]) inputs_width += static_cast<int>(nb.value.size());
      if (L.state_rate.rows() != slot.size || L.state_rate.cols() != inputs_width)
        throw Error("reference: agent " + std::to_string(setup_.agents[a].id) + ": Jacobian of the state rate is " +
                    std::to_string(L.state_rate.rows()) + "x" + std::to_string(L.state_rate.cols()) + ", expected " +
                    std::to_string(slot.size) + "x" + std::to_string(inputs_width));
      // Rows of the driven actuation, as LawRates::actuation lists them.
      int u_rows = 0;
      for (const ActuationOutput& out : e.rates[a].actuation) u_rows += static_cast<int>(out.value.size());
      if (L.actuation.rows() != u_rows || (u_rows > 0 && L.actuation.cols() != inputs_width))
        throw Error("reference: agent " + std::to_string(setup_.agents[a].id) + ": Jacobian of the actuation has the wrong shape");
      auto place = [&](const Eigen::MatrixXd& block_rows, auto&& add) {
        // block_rows: rows of ∂(·)/∂(y, s, m); add(cols of z, matrix)
        if (m > 0) add(0, nx_, Eigen::MatrixXd(block_rows.leftCols(m) * Hy));
        add(slot.offset, slot.size, Eigen::MatrixXd(block_rows.middleCols(m, slot.size)));
        int col = m + slot.size;
        for (std::size_t k = 0; k < e.neighbours[a].size(); ++k) {
          const int width = static_cast<int>(e.neighbours[a][k].value.size());
          if (width == 0) continue;
          const std::size_t ja = static_cast<std::size_t>(e.neighbour_index[a][k]);
          if (slots_[ja].live) {
            const AgentSlot& js = slots_[ja];
            const Eigen::MatrixXd M = setup_.agents[ja].law->message_jacobian(t, z.segment(js.offset, js.size));
            add(js.offset, js.size,
                Eigen::MatrixXd(block_rows.middleCols(col, width) * e.neighbour_scale[a][k].asDiagonal() * M));
          }
          col += width;
        }
      };
      place(L.state_rate, [&](int c0, int width, const Eigen::MatrixXd& block) {
        J.block(slot.offset, c0, slot.size, width) += block;
      });
      int r0 = 0;
      for (const ActuationOutput& out : e.rates[a].actuation) {
        const InputSlot& in = input_slot(a, out.channel);
        const Eigen::MatrixXd rows = L.actuation.middleRows(r0, in.size);
        const Eigen::VectorXd sc = e.u_scale.segment(in.offset, in.size);
        place(rows, [&](int c0, int width, const Eigen::MatrixXd& block) {
          dU.block(in.offset, c0, in.size, width) += sc.asDiagonal() * block;
        });
        r0 += in.size;
      }
    }
    Eigen::MatrixXd fx, fu;
    plant_.jacobian(t, x, e.u, w_, fx, fu);
    J.topLeftCorner(nx_, nx_) = fx;
    if (plant_.input_size() > 0) J.topRows(nx_) += fu * dU;
  }

  int root_count() const override { return roots_; }
  void roots(double t, const Eigen::VectorXd& z, Eigen::Ref<Eigen::VectorXd> g) const override {
    Evaluation& e = scratch_;
    inputs(t, z, active_, e);
    for (std::size_t a = 0; a < slots_.size(); ++a) {
      const AgentSlot& slot = slots_[a];
      if (slot.root_count == 0) continue;
      setup_.agents[a].law->roots(law_inputs(t, a, e), z.segment(slot.offset, slot.size),
                                  g.segment(slot.root_offset, slot.root_count));
    }
  }

  /// What receiver a holds of sender j (after a delivery).
  void deliver(std::size_t receiver, int from, Eigen::VectorXd value) {
    for (HeldNeighbour& h : held_[receiver])
      if (h.from == from) {
        h.value = std::move(value);
        return;
      }
    throw Error("reference: delivery to a non-neighbour");
  }
  /// The attack indices on estimate:from->receiver.
  const std::vector<int>& link_attacks(std::size_t receiver, int from) const {
    const ReferenceAgent& agent = setup_.agents[receiver];
    for (std::size_t n = 0; n < agent.in_neighbours.size(); ++n)
      if (agent.in_neighbours[n] == from) return slots_[receiver].link_attacks[n];
    throw Error("reference: no link");
  }
  std::size_t index_of(int id) const { return static_cast<std::size_t>(index_of_.at(id)); }
  const std::vector<char>& mode() const { return active_; }

 private:
  /// The attacks targeting `link` (and `channel`); they must have the form the link needs.
  std::vector<int> targeting(const LinkId& link, int channel, bool signal) const {
    std::vector<int> out;
    for (std::size_t k = 0; k < setup_.attacks.size(); ++k) {
      const ContinuousAttack& a = *setup_.attacks[k];
      if (!a.targets(link, channel)) continue;
      if (signal && !a.acts_on_signals())
        throw Error("reference: attack '" + a.name() + "' (" + a.kind() + ") on " + to_string(link) +
                    " has no continuous-time form on a continuous signal");
      if (!signal && !a.acts_on_transmissions())
        throw Error("reference: attack '" + a.name() + "' (" + a.kind() + ") on " + to_string(link) +
                    " has no form on event-triggered transmissions");
      out.push_back(static_cast<int>(k));
    }
    return out;
  }
  const InputSlot& input_slot(std::size_t agent, int channel) const {
    if (channel < 0 || channel >= static_cast<int>(inputs_.size()) ||
        inputs_[static_cast<std::size_t>(channel)].driver != static_cast<int>(agent))
      throw Error("reference: agent " + std::to_string(setup_.agents[agent].id) + " drives input channel " +
                  std::to_string(channel) + ", which it does not declare");
    return inputs_[static_cast<std::size_t>(channel)];
  }

  ReferenceSetup& setup_;
  const PlantModel& plant_;
  int nx_ = 0, n_ = 0, roots_ = 0;
  std::vector<AgentSlot> slots_;
  std::vector<InputSlot> inputs_;
  std::vector<int> agent_index_;
  std::map<int, int> index_of_;
  std::vector<std::vector<HeldNeighbour>> held_;
  std::vector<char> active_;
  Eigen::VectorXd w_;
  mutable Evaluation scratch_;
};

/// The instants in (0, end) where the right-hand side may jump.
std::vector<double> switch_instants(const ReferenceSetup& setup, double end) {
  std::set<double> out;
  for (const auto& a : setup.attacks)
    for (const auto& [s, e] : a->windows()) {
      if (s > 0.0 && s < end) out.insert(s);
      if (e > 0.0 && e < end) out.insert(e);
    }
  return {out.begin(), out.end()};
}

}  // namespace

ReferenceOutcome run_reference(ReferenceSetup& setup, ReferenceObserver& observer) {
  if (!setup.plant) throw Error("reference: no plant");
  if (!(setup.step > 0.0) || setup.steps < 0) throw Error("reference: need step > 0 and steps >= 0");
  if (setup.record_every < 1) throw Error("reference: record_every must be >= 1");
  ClosedLoop loop(setup);
  const double h = setup.step;
  const long K = setup.steps;
  const double t_end = static_cast<double>(K) * h;
  const bool noisy = setup.plant->noise_size() > 0;
  auto noise_at = [&](long k) -> Eigen::VectorXd {
    if (!noisy) return Eigen::VectorXd();
    if (!setup.noise) throw Error("reference: the plant has noise but no noise source was given");
    Eigen::VectorXd w = setup.noise(k);
    if (w.size() != setup.plant->noise_size()) throw Error("reference: the noise source gave the wrong size");
    return w;
  };

  ReferenceOutcome outcome;
  std::unique_ptr<SteppingIntegrator> owned = make_stepping_integrator(loop.size(), setup.integrator);
  SteppingIntegrator& integrator = *owned;
  Eigen::VectorXd z(loop.size());
  z.head(loop.nx()) = setup.plant->initial_state();
  for (std::size_t a = 0; a < loop.agents(); ++a) {
    const Eigen::VectorXd s0 = setup.agents[a].law->initial_state();
    if (s0.size() != loop.slot(a).size) throw Error("reference: agent " + std::to_string(setup.agents[a].id) + ": initial state of the wrong size");
    z.segment(loop.slot(a).offset, loop.slot(a).size) = s0;
  }
  const std::vector<double> switches = switch_instants(setup, t_end);
  std::vector<int> transmissions(loop.agents(), 0);  // since the last sample
  double t = 0.0;
  long next_sample = 0;
  Evaluation e;

  // The decisions of one instant: agents in `deciding` with their fired roots.
  auto decide = [&](double at, const std::vector<std::pair<std::size_t, std::vector<int>>>& deciding, bool initial) {
    loop.inputs(at, z, loop.mode(), e);
    std::vector<std::size_t> senders;
    for (const auto& [a, fired] : deciding) {
      const AgentSlot& slot = loop.slot(a);
      Eigen::VectorXd s = z.segment(slot.offset, slot.size);
      if (setup.agents[a].law->on_event(loop.law_inputs(at, a, e), s, fired, initial)) senders.push_back(a);
      if (s.size() != slot.size) throw Error("reference: on_event resized the state");
      z.segment(slot.offset, slot.size) = s;
    }
    for (std::size_t a : senders) {
      const ReferenceAgent& agent = setup.agents[a];
      const AgentSlot& slot = loop.slot(a);
      const Eigen::VectorXd value = agent.law->message(at, z.segment(slot.offset, slot.size));
      ++transmissions[a];
      for (int to : agent.out_neighbours) {
        const std::size_t r = loop.index_of(to);
        ReferenceTransmission tx;
        tx.t = at;
        tx.from = agent.id;
        tx.to = to;
        tx.sent = value;
        tx.received = value;
        for (int k : loop.link_attacks(r, agent.id)) {
          const ContinuousAttack& attack = *setup.attacks[static_cast<std::size_t>(k)];
          if (!attack.active_at(at)) continue;
          const Eigen::VectorXd before = tx.received;
          if (!attack.apply_to_transmission(at, tx.received)) {
            tx.delivered = false;
            tx.attack = attack.name();
            break;
          }
          if (tx.received != before) {
            tx.altered = true;
            tx.attack = attack.name();
          }
        }
        if (tx.delivered) loop.deliver(r, agent.id, tx.received);
        observer.on_transmission(tx);
      }
    }
  };

  // The samples t_k <= up_to (state at t_k from `state_at`).
  std::vector<char> sample_mode(setup.attacks.size(), 0);
  auto take_samples = [&](double up_to, auto&& state_at) {
    while (next_sample <= K && static_cast<double>(next_sample) * h <= up_to * (1.0 + 1e-15) + 1e-300) {
      const double tk = static_cast<double>(next_sample) * h;
      const Eigen::VectorXd zk = state_at(tk);
      for (std::size_t i = 0; i < setup.attacks.size(); ++i) sample_mode[i] = setup.attacks[i]->active_at(tk) ? 1 : 0;
      loop.inputs(tk, zk, sample_mode, e);
      std::vector<ReferenceAgentSample> agents;
      for (std::size_t a = 0; a < loop.agents(); ++a) {
        const AgentSlot& slot = loop.slot(a);
        SampleContext context;
        context.k = next_sample;
        context.transmissions_since_last = transmissions[a];
        transmissions[a] = 0;
        setup.agents[a].law->sample(loop.law_inputs(tk, a, e), zk.segment(slot.offset, slot.size), context);
        agents.push_back({setup.agents[a].id, e.y[a], setup.agents[a].law.get()});
      }
      if (next_sample % setup.record_every == 0 || next_sample == K)
        observer.on_sample(next_sample, tk, zk.head(loop.nx()), agents);
      outcome.samples_recorded = next_sample + 1;
      ++next_sample;
    }
  };

  try {
    loop.set_mode(0.0, noise_at(0));
    for (std::size_t i = 0; i < setup.attacks.size(); ++i)
      if (setup.attacks[i]->active_at(0.0)) observer.on_attack_switch(0.0, *setup.attacks[i], true);
    {
      std::vector<std::pair<std::size_t, std::vector<int>>> all;
      for (std::size_t a = 0; a < loop.agents(); ++a) all.push_back({a, {}});
      decide(0.0, all, true);
    }
    take_samples(0.0, [&](double) { return z; });
    std::size_t next_switch = 0;
    double first_step = 0.0;
    constexpr int kCollapsedStepLimit = 50;
    int collapsed_steps = 0;
    while (t < t_end) {
      // The interval [t, stop): no jump of the right-hand side inside.
      while (next_switch < switches.size() && switches[next_switch] <= t) ++next_switch;
      double stop = t_end;
      if (next_switch < switches.size()) stop = std::min(stop, switches[next_switch]);
      long k_here = static_cast<long>(std::floor(t / h + 1e-9));
      if (noisy) stop = std::min(stop, static_cast<double>(k_here + 1) * h);
      integrator.reset(t, z, first_step);
      while (t < stop) {
        const IntegrationStep step = integrator.step(loop, stop);
        t = step.t;
        // Samples inside the step (the interpolant), then the state at its end.
        const Eigen::VectorXd z_end = integrator.state();
        take_samples(t, [&](double tk) {
          if (tk >= t) return z_end;
          Eigen::VectorXd zk;
          integrator.interpolate(loop, tk, zk);
          return zk;
        });
        z = z_end;
        loop.evaluate(t, z, e);
        for (std::size_t a = 0; a < loop.agents(); ++a)
          setup.agents[a].law->observe(loop.law_inputs(t, a, e), z.segment(loop.slot(a).offset, loop.slot(a).size));
        if (integrator.last_step() > 0.0) first_step = integrator.last_step();
        observer.on_step(t, integrator.last_step(), integrator.statistics(), z);
        // A step that no longer moves t (h below a few ulps of t) succeeds for
        // ever near a finite-time escape: the solution is not resolvable there.
        if (integrator.last_step() <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(t))) {
          if (++collapsed_steps >= kCollapsedStepLimit) {
            Eigen::Index largest = 0;
            z.cwiseAbs().maxCoeff(&largest);
            throw SolverError("the step size collapsed to " + number(integrator.last_step()) + " s for " +
                              std::to_string(kCollapsedStepLimit) + " steps (t + h = t): the solution escapes; largest |" +
                              component_name(setup, largest) + "| = " + number(std::abs(z[largest])));
          }
        } else {
          collapsed_steps = 0;
        }
        if (!step.roots.empty()) {
          std::vector<std::pair<std::size_t, std::vector<int>>> deciding;
          for (std::size_t a = 0; a < loop.agents(); ++a) {
            const AgentSlot& slot = loop.slot(a);
            std::vector<int> fired(static_cast<std::size_t>(slot.root_count), 0);
            bool any = false;
            for (int r = 0; r < slot.root_count; ++r) {
              fired[static_cast<std::size_t>(r)] = step.roots[static_cast<std::size_t>(slot.root_offset + r)];
              any = any || fired[static_cast<std::size_t>(r)] != 0;
            }
            if (any) deciding.push_back({a, std::move(fired)});
          }
          decide(t, deciding, false);
          ++outcome.events;
          integrator.reset(t, z, first_step);
        }
      }
      // At `stop`: the next interval's mode.
      if (t < t_end) {
        const std::vector<char> before = loop.mode();
        const long k_next = static_cast<long>(std::floor(t / h + 1e-9));
        loop.set_mode(t, noise_at(k_next));
        for (std::size_t i = 0; i < setup.attacks.size(); ++i)
          if (before[i] != loop.mode()[i]) observer.on_attack_switch(t, *setup.attacks[i], loop.mode()[i] != 0);
      }
    }
    take_samples(t_end, [&](double) { return z; });
    outcome.completed = next_sample > K;
    if (!outcome.completed) outcome.failure = "reference: stopped before the last sample";
  } catch (const Error& err) {
    outcome.completed = false;
    outcome.failure = std::string(err.what()) + " [reference at t = " + number(t) + " s]";
  }
  outcome.t_end = t;
  outcome.integrator = integrator.statistics();
  return outcome;
}

}  // namespace resbed
