#include "chapters/ch6/containment_harness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "plant/composite_plant_model.hpp"
#include "chapters/ch6/containment_graph.hpp"
#include "chapters/ch6/containment_metrics.hpp"
#include "chapters/ch6/containment_nussbaum_follower.hpp"
#include "chapters/ch6/double_pendulum_model.hpp"
#include "chapters/ch6/output_regressors.hpp"
#include "resbed/cvode_integrator.hpp"
#include "resbed/errors.hpp"
#include "resbed/ode_system.hpp"

namespace resbed::ch6 {

namespace {

constexpr int kFollowers = 3, kLeaders = 3, kQ = 2;

/// x' = f(t, x, u_k, 0) with u_k held.
class HeldPlantOde final : public OdeSystem {
 public:
  HeldPlantOde(const PlantModel& m, const Eigen::VectorXd& u) : m_(m), u_(u), w_(Eigen::VectorXd::Zero(m.noise_size())) {}
  int size() const override { return m_.state_size(); }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    m_.derivatives(t, x, u_, w_, xdot);
  }

 private:
  const PlantModel& m_;
  const Eigen::VectorXd& u_;
  Eigen::VectorXd w_;
};

/// Plant and the followers' controller states as one ODE, with ū_i(t) from
/// the control law on y_i(t) (HarnessConfig::continuous_control).
class JointClosedLoopOde final : public OdeSystem {
 public:
  JointClosedLoopOde(const CompositePlantModel& plant, const std::vector<ContainmentNussbaumFollower>& followers,
                     std::vector<Eigen::VectorXd> effectiveness)
      : plant_(plant), followers_(followers), effectiveness_(std::move(effectiveness)) {}
  int size() const override {
    int n = plant_.state_size();
    for (const auto& f : followers_) n += f.law().layout().size;
    return n;
  }
  void rhs(double t, const Eigen::VectorXd& z, Eigen::VectorXd& zdot) const override {
    const Eigen::VectorXd x = z.head(plant_.state_size());
    Eigen::VectorXd u(plant_.input_size()), sdot, xdot;
    int off = plant_.state_size();
    for (size_t i = 0; i < followers_.size(); ++i) {
      const ContainmentNussbaumLaw& law = followers_[i].law();
      const int n = law.layout().size;
      const Eigen::VectorXd s = z.segment(off, n);
      FollowerHeldInputs held = followers_[i].held_inputs();
      held.y = plant_.measure(t, x, static_cast<int>(i) + 1, 0);
      held.u = law.control(t, s, held).u;
      law.derivatives(t, s, held, sdot);
      zdot.segment(off, n) = sdot;
      u.segment(plant_.input_offset(static_cast<int>(i)), held.u.size()) = effectiveness_[i].cwiseProduct(held.u);
      off += n;
    }
    plant_.derivatives(t, x, u, Eigen::VectorXd::Zero(plant_.noise_size()), xdot);
    zdot.head(plant_.state_size()) = xdot;
  }

 private:
  const CompositePlantModel& plant_;
  const std::vector<ContainmentNussbaumFollower>& followers_;
  std::vector<Eigen::VectorXd> effectiveness_;
};

AgentEventStats event_stats(int agent, const EventTrigger& trigger) {
  AgentEventStats s;
  s.agent = agent;
  s.transmissions = trigger.events();
  s.decisions = trigger.decisions();
  s.min_inter_event = trigger.min_inter_event();
  s.iota_estimate = trigger.iota_estimate();
  // Lemma 6.3.1 is about the event rule; with continuous communication there is no bound to compare.
  s.bound = trigger.mode() == EventTrigger::Mode::kEvent
                ? inter_event_lower_bound(trigger.lambda(), trigger.sigma(), trigger.iota_estimate())
                : std::numeric_limits<double>::quiet_NaN();
  s.max_psi_rate = trigger.max_rate();
  return s;
}

}  // namespace

HarnessResult run_containment(const HarnessConfig& config) {
  if (!(config.step > 0.0) || !(config.duration >= config.step) || !(config.tail_fraction > 0.0) ||
      config.tail_fraction > 1.0)
    throw Error("run_containment: need step > 0, duration >= step, 0 < tail_fraction <= 1");
  const ContainmentGraph graph = ContainmentGraph::thesis_section_6_5();
  const Eigen::MatrixXd W = graph.containment_weights();

  std::vector<CompositePlantModel::Body> bodies;
  for (int i = 1; i <= kFollowers; ++i)
    bodies.push_back({std::make_shared<DoublePendulumModel>(thesis_follower(i)), "f" + std::to_string(i), {{i, i}}});
  const CompositePlantModel plant(bodies);
  CvodeIntegrator plant_integrator(plant.state_size(), config.plant_integrator);
  Eigen::VectorXd x = plant.initial_state();

  auto regressors = std::make_shared<DoublePendulumRegressors>();
  std::vector<ContainmentNussbaumFollower> followers;
  followers.reserve(kFollowers);
  for (int i = 1; i <= kFollowers; ++i) {
    std::map<int, double> in;
    for (int j : graph.in_neighbours(i)) in[j] = graph.weight(i, j);
    followers.emplace_back(i, config.follower, regressors, in);
  }
  std::vector<ContainmentLeader> leaders;
  leaders.reserve(kLeaders);
  for (int j = kFollowers + 1; j <= kFollowers + kLeaders; ++j)
    leaders.emplace_back(j, thesis_leader_reference(j), config.leader_lambda, config.follower.sigma,
                         config.leader_communication, config.leader_start, config.leader_integrator);

  std::unique_ptr<CvodeIntegrator> joint;
  if (config.continuous_control) {
    int n = plant.state_size();
    for (const auto& f : followers) n += f.law().layout().size;
    joint = std::make_unique<CvodeIntegrator>(n, config.follower.integrator);
  }
  HarnessResult result;
  result.followers.resize(kFollowers);
  if (config.trace_every > 0) {
    result.trace_columns = {"t"};
    for (int i = 1; i <= kFollowers; ++i)
      for (const char* c : {"y1", "y2", "r1", "r2", "eta1", "eta2", "u1", "u2", "beta1", "beta2", "event", "phi_hat",
                            "alpha_gradient"})
        result.trace_columns.push_back("f" + std::to_string(i) + "." + c);
    for (int j = kFollowers + 1; j <= kFollowers + kLeaders; ++j)
      for (const char* c : {"y1", "y2", "event"}) result.trace_columns.push_back("l" + std::to_string(j) + "." + c);
  }

  const long steps = std::lround(config.duration / config.step);
  const double tail_start = (1.0 - config.tail_fraction) * steps * config.step;
  std::map<int, std::vector<NeighbourPsi>> inbox, outbox;  // receiver -> values (sender ascending)
  std::vector<long> tail_samples(kFollowers, 0), tail_inside(kFollowers, 0);
  Eigen::VectorXd u_applied = Eigen::VectorXd::Zero(plant.input_size());
  long k = 0;
  double t = 0.0;
  try {
    for (k = 0; k <= steps; ++k) {
      t = k * config.step;
      // 1. samples and decisions at t_k
      for (auto& l : leaders) l.sample(t);
      for (int i = 0; i < kFollowers; ++i) {
        auto& box = inbox[i + 1];
        std::sort(box.begin(), box.end(), [](const NeighbourPsi& a, const NeighbourPsi& b) { return a.from < b.from; });
        followers[static_cast<size_t>(i)].sample(t, plant.measure(t, x, i + 1, 0), box);
      }
      // 2. transmissions, delivered in step k + 1
      outbox.clear();
      auto post = [&](int from, const std::optional<Eigen::VectorXd>& value) {
        if (!value) return;
        for (int to : graph.out_neighbours(from)) outbox[to].push_back({from, *value});
      };
      for (const auto& l : leaders) post(l.agent(), l.transmission());
      for (const auto& f : followers) post(f.agent(), f.transmission());
      // metrics at t_k
      Eigen::VectorXd Y(kLeaders * kQ);
      std::vector<Eigen::Vector2d> points;
      for (int j = 0; j < kLeaders; ++j) {
        Y.segment(j * kQ, kQ) = leaders[static_cast<size_t>(j)].output();
        points.emplace_back(Y.segment(j * kQ, kQ));
      }
      const std::vector<Eigen::Vector2d> hull = convex_hull(points);
      const Eigen::VectorXd r = containment_reference(W, Y, kQ);
      const bool in_tail = t >= tail_start - 1e-9;
      std::vector<double> row;
      if (config.trace_every > 0 && k % config.trace_every == 0) row.push_back(t);
      for (int i = 0; i < kFollowers; ++i) {
        const auto& f = followers[static_cast<size_t>(i)];
        FollowerStats& st = result.followers[static_cast<size_t>(i)];
        const Eigen::VectorXd y = plant.measure(t, x, i + 1, 0);
        const Eigen::VectorXd ri = r.segment(i * kQ, kQ);
        const double err = containment_error(y, ri);
        const double dist = distance_to_hull(hull, Eigen::Vector2d(y));
        const bool inside = dist <= config.hull_tolerance;
        if (!inside) st.last_outside_time = t;
        const FollowerDiagnostics& d = f.diagnostics();
        st.max_abs_u = std::max(st.max_abs_u, d.u.cwiseAbs().maxCoeff());
        st.beta_max = std::max(st.beta_max, d.beta.cwiseAbs().maxCoeff());
        st.max_abs_gain = std::max(st.max_abs_gain, d.gain.cwiseAbs().maxCoeff());
        st.max_abs_y = std::max(st.max_abs_y, y.cwiseAbs().maxCoeff());
        st.max_abs_ydot = std::max(st.max_abs_ydot, x.segment(plant.state_offset(i) + 2, 2).cwiseAbs().maxCoeff());
        st.max_abs_controller_state = std::max(st.max_abs_controller_state, f.state().cwiseAbs().maxCoeff());
        st.max_alpha_gradient = std::max(st.max_alpha_gradient, d.alpha_gradient);
        st.max_step2_rate = std::max(st.max_step2_rate, d.step2_rate);
        st.max_phi_hat = std::max(st.max_phi_hat, d.phi_hat);
        st.containment_error_final = err;
        if (in_tail) {
          ++tail_samples[static_cast<size_t>(i)];
          if (inside) ++tail_inside[static_cast<size_t>(i)];
          st.containment_error_tail = std::max(st.containment_error_tail, err);
          st.hull_distance_tail = std::max(st.hull_distance_tail, dist);
          st.filter_error_tail = std::max(st.filter_error_tail, (d.eta1 - ri).norm());
          st.tracking_error_tail = std::max(st.tracking_error_tail, d.z1.norm());
        }
        if (!row.empty()) {
          row.insert(row.end(), {y[0], y[1], ri[0], ri[1], d.eta1[0], d.eta1[1], d.u[0], d.u[1], d.beta[0], d.beta[1],
                                 d.event ? 1.0 : 0.0, d.phi_hat, d.alpha_gradient});
        }
      }
      if (!row.empty()) {
        for (const auto& l : leaders) {
          const Eigen::VectorXd y = l.output();
          row.insert(row.end(), {y[0], y[1], l.trigger().last_was_event() ? 1.0 : 0.0});
        }
        result.trace.push_back(std::move(row));
      }
      result.t_end = t;
      result.steps = k;
      if (k == steps) break;
      // 3. faults on the actuation samples, 4. integrate to t_{k+1}
      for (int i = 0; i < kFollowers; ++i)
        u_applied.segment(plant.input_offset(i), kQ) =
            config.faults.apply(i + 1, t, followers[static_cast<size_t>(i)].actuation());
      const double t_next = (k + 1) * config.step;
      for (auto& l : leaders) l.advance(t_next);
      if (!config.continuous_control) {
        const HeldPlantOde ode(plant, u_applied);
        plant_integrator.reset(t, x);  // u jumps at t_k
        plant_integrator.advance_to(ode, t_next, x);
        for (auto& f : followers) f.advance(t_next);
      } else {
        std::vector<Eigen::VectorXd> effectiveness;
        Eigen::VectorXd z(joint->size());
        z.head(plant.state_size()) = x;
        int off = plant.state_size();
        for (int i = 0; i < kFollowers; ++i) {
          effectiveness.push_back(config.faults.effectiveness(i + 1, kQ, t));
          const Eigen::VectorXd& s = followers[static_cast<size_t>(i)].state();
          z.segment(off, s.size()) = s;
          off += static_cast<int>(s.size());
        }
        const JointClosedLoopOde ode(plant, followers, effectiveness);
        joint->reset(t, z);  // neighbour values and faults may jump at t_k
        joint->advance_to(ode, t_next, z);
        x = z.head(plant.state_size());
        off = plant.state_size();
        for (auto& f : followers) {
          const int n = static_cast<int>(f.state().size());
          f.adopt_state(t_next, z.segment(off, n));
          off += n;
        }
      }
      inbox = std::move(outbox);
      outbox = {};
    }
    result.completed = true;
  } catch (const Error& e) {
    result.completed = false;
    result.failure = e.what();
  }
  for (int i = 0; i < kFollowers; ++i) {
    FollowerStats& st = result.followers[static_cast<size_t>(i)];
    st.events = event_stats(i + 1, followers[static_cast<size_t>(i)].trigger());
    st.in_hull_fraction_tail = tail_samples[static_cast<size_t>(i)] > 0
                                   ? static_cast<double>(tail_inside[static_cast<size_t>(i)]) /
                                         static_cast<double>(tail_samples[static_cast<size_t>(i)])
                                   : 0.0;
  }
  for (const auto& l : leaders) result.leaders.push_back(event_stats(l.agent(), l.trigger()));
  return result;
}

}  // namespace resbed::ch6
