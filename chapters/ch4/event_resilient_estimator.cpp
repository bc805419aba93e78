#include "chapters/ch4/event_resilient_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "resbed/errors.hpp"

namespace resbed {

/// The ODE of w = [xhat; dhat; epshat; varpi] over one step, the inputs held
/// by the estimator (y_i, xi*_i, sbar_i) read through it.
class EventResilientEstimator::Dynamics final : public OdeSystem {
 public:
  explicit Dynamics(const EventResilientEstimator& e) : e_(e) {}
  int size() const override { return static_cast<int>(e_.w_.size()); }
  void rhs(double t, const Eigen::VectorXd& w, Eigen::VectorXd& wdot) const override {
    e_.derivative_into(t, w, e_.xi_held_, wdot);
  }

 private:
  const EventResilientEstimator& e_;
};

EventResilientEstimator::EventResilientEstimator(const LinearExosystemSpec& plant, const EventResilientSpec& spec,
                                                 const AgentSetup& setup)
    : SampledAgent(setup, plant.state_size(), "event_resilient estimator of agent " + std::to_string(setup.id)),
      nx_(plant.state_size()),
      nd_(plant.disturbance_size()),
      spec_(spec),
      A_(plant.A),
      B_(plant.B),
      S_(plant.S),
      F_(plant.F),
      phi_(spec.phi) {
  const SensorSpec& sensor = plant.sensor(setup.id);
  m_ = sensor.output_size();
  require(measurement_size() == m_, "the agent's channels do not match its sensor");
  C_ = sensor.stacked_C();
  D_ = nd_ > 0 ? sensor.stacked_D() : Eigen::MatrixXd::Zero(m_, 0);
  require(F_.rows() == nx_ && F_.cols() == 1, "F must be n_x x 1");
  require(spec.K.rows() == nx_ && spec.K.cols() == m_, "K must be n_x x m_i");
  require(spec.G.rows() == nd_ && spec.G.cols() == m_, "G must be n_d x m_i");
  require(spec.M.rows() == nx_ && spec.M.cols() == nx_, "M must be n_x x n_x");
  require(spec.J.rows() == nd_ && spec.J.cols() == nx_, "J must be n_d x n_x");
  require(spec.W.rows() == 1 && spec.W.cols() == m_, "W must be 1 x m_i");
  require(spec.x0.size() == nx_ && spec.d0.size() == nd_, "x0/d0 sizes");
  require(D_.rows() == m_ && D_.cols() == nd_, "D must be m_i x n_d");
  if (spec.compensation == Compensation::kOracle) oracle_.emplace(spec.oracle_signal);
  adaptive_ = spec.compensation == Compensation::kAdaptive;
  use_cvode(nx_ + nd_ + 2, spec.integrator);
  w_ = Eigen::VectorXd::Zero(nx_ + nd_ + 2);
  w_.head(nx_) = spec.x0;
  if (spec.disturbance_observer) w_.segment(nx_, nd_) = spec.d0;
  w_(nx_ + nd_) = spec.eps_hat0;
  w_(nx_ + nd_ + 1) = spec.varpi0;
  sigma_steps_ = std::max<int64_t>(1, std::llround(spec.sigma / h()));
  sync_estimate();
  s_bar_ = signal();
  s_star_own_ = s_bar_;
  last_delivered_ = s_bar_;  // s_i(t_i,-1): before any delivery, the initial value stands in
}

void EventResilientEstimator::sync_estimate() { z_ = w_.head(nx_ + nd_); }

Eigen::VectorXd EventResilientEstimator::signal() const { return w_.head(nx_) + B_ * w_.segment(nx_, nd_); }

Eigen::VectorXd EventResilientEstimator::xi_star() const {
  Eigen::VectorXd xi = Eigen::VectorXd::Zero(nx_);
  for (const auto& [j, n] : neighbours())
    if (n.value) xi += n.a * (s_star_own_ - *n.value);
  return xi;
}

double EventResilientEstimator::v_of(double t, double wd, double eps_hat) const {
  if (spec_.compensation == Compensation::kNone) return 0.0;
  if (spec_.compensation == Compensation::kOracle) return t >= spec_.oracle_from - 1e-9 * h() ? (*oracle_)(t) : 0.0;
  const double p = phi(t);
  const double num = eps_hat * eps_hat * p * p;
  return spec_.compensation_sign * num / std::sqrt(wd * wd * num + spec_.epsilon) * wd;
}

double EventResilientEstimator::compensation(double t) const {
  const Eigen::VectorXd xh = w_.head(nx_), dh = w_.segment(nx_, nd_);
  const Eigen::VectorXd delta =
      has_measurement() ? Eigen::VectorXd(measurement() - C_ * xh - D_ * dh) : Eigen::VectorXd::Zero(m_);
  return v_of(t, (spec_.W * delta)(0), eps_hat());
}

Eigen::VectorXd EventResilientEstimator::derivative(double t, const Eigen::VectorXd& w) const {
  Eigen::VectorXd wdot(w.size());
  derivative_into(t, w, xi_star(), wdot);
  return wdot;
}

// Each product is evaluated on its own into a scratch vector, exactly as
// Eigen evaluates a product nested in a coefficient-wise expression into a
// temporary, and the sums keep their order, so the result is bit-identical
// to the expressions in the comments (the committed ch4 digests pin this).
void EventResilientEstimator::derivative_into(double t, const Eigen::VectorXd& w, const Eigen::VectorXd& xi,
                                              Eigen::VectorXd& wdot) const {
  Scratch& s = scratch_;
  const auto xh = w.head(nx_);
  const auto dh = w.segment(nx_, nd_);
  const double eh = w(nx_ + nd_), vp = w(nx_ + nd_ + 1);
  // delta = y - C xhat - D dhat (0 before the first measurement)
  s.delta.resize(m_);
  if (has_measurement()) {
    s.delta.noalias() = measurement() - C_ * xh - D_ * dh;
  } else {
    s.delta.setZero();
  }
  s.wd.noalias() = spec_.W * s.delta;
  const double wd = s.wd(0);
  // xhat' = A xhat + K delta + M xi + B dhat + F v
  s.Axh.noalias() = A_ * xh;
  s.Kdelta.noalias() = spec_.K * s.delta;
  s.Mxi.noalias() = spec_.M * xi;
  s.Bdh.noalias() = B_ * dh;
  wdot.resize(w.size());
  wdot.head(nx_) = s.Axh + s.Kdelta + s.Mxi + s.Bdh + F_.col(0) * v_of(t, wd, eh);
  if (spec_.disturbance_observer) {
    // dhat' = S dhat + G delta + J xi
    s.disturbance.noalias() = S_ * dh + spec_.G * s.delta + spec_.J * xi;
    wdot.segment(nx_, nd_) = s.disturbance;
  } else {
    wdot.segment(nx_, nd_).setZero();
  }
  wdot(nx_ + nd_) = adaptive_ ? -spec_.a1 * eh + 2.0 * spec_.a2 * phi(t) * std::abs(wd) : 0.0;
  // mu = xhat + B dhat - sbar
  s.mu.noalias() = xh + s.Bdh - s_bar_;
  wdot(nx_ + nd_ + 1) = -spec_.rho * vp - spec_.q * s.mu.squaredNorm() + spec_.varsigma;
}

void EventResilientEstimator::advance(uint32_t k) {
  const double t0 = k * h(), t1 = (k + 1) * h();
  xi_held_ = xi_star();  // held over [t_k, t_{k+1})
  const Dynamics dynamics(*this);
  integrate(dynamics, t0, t1, w_);
  t_ = t1;
  sync_estimate();
}

std::optional<Eigen::VectorXd> EventResilientEstimator::transmission(uint32_t k) {
  const int64_t index = static_cast<int64_t>(k) + 1;  // the instant t_{k+1}
  bool fire = false;
  if (last_event_index_ < 0 || spec_.trigger == Trigger::kPeriodic) {
    fire = true;
  } else if (dos_mode_) {
    fire = index - last_event_index_ >= sigma_steps_;
  } else {
    fire = mu().squaredNorm() >= varpi();
  }
  if (!fire) return std::nullopt;
  if (last_event_index_ >= 0) {
    if (dos_mode_) {
      ++events_dos_mode_;
    } else {
      ++events_event_mode_;
      const int64_t gap = index - last_event_index_;
      if (min_event_mode_interval_ < 0 || gap < min_event_mode_interval_) min_event_mode_interval_ = gap;
    }
  }
  const Eigen::VectorXd s = signal();
  s_bar_ = s;
  s_star_own_ = s;  // optimistic until the acknowledgements say otherwise (4.13)
  outstanding_[k] = s;
  last_event_index_ = index;
  return s;
}

void EventResilientEstimator::on_outcome(const TransmissionOutcome& outcome) {
  const bool acknowledged = outcome.acknowledged;
  auto it = outstanding_.find(outcome.sent_step);
  if (it == outstanding_.end()) return;
  const bool newest = std::next(it) == outstanding_.end();
  if (acknowledged) {
    last_delivered_ = it->second;
    if (dos_mode_) dos_mode_ = false;
  } else {
    if (!dos_mode_) ++dos_mode_entries_;
    dos_mode_ = true;
    // (4.13): the neighbours still hold what they last received.
    if (newest) s_star_own_ = *last_delivered_;
  }
  outstanding_.erase(outstanding_.begin(), std::next(it));
}

std::vector<InternalColumn> EventResilientEstimator::internal_columns() const {
  return {{"eps_hat", InternalRole::kSignal, ""},   {"varpi", InternalRole::kThreshold, "mu_sq"},
          {"mu_sq", InternalRole::kSignal, ""},     {"event", InternalRole::kFlag, ""},
          {"dos_mode", InternalRole::kFlag, "varpi"},    {"v", InternalRole::kSignal, ""}};
}

Eigen::VectorXd EventResilientEstimator::internals() const {
  Eigen::VectorXd v(6);
  const int64_t now = std::llround(t_ / h());
  v << eps_hat(), varpi(), mu().squaredNorm(), (last_event_index_ == now ? 1.0 : 0.0), (dos_mode_ ? 1.0 : 0.0),
      compensation(t_);
  return v;
}

nlohmann::json EventResilientEstimator::final_stats() const {
  nlohmann::json j{{"epsilon_hat_final", eps_hat()},
                   {"events_in_event_mode", events_event_mode_},
                   {"events_in_dos_mode", events_dos_mode_},
                   {"dos_mode_entries", dos_mode_entries_}};
  j["min_inter_event_event_mode_s"] =
      min_event_mode_interval_ > 0 ? nlohmann::json(min_event_mode_interval_ * h()) : nlohmann::json(nullptr);
  return j;
}

}  // namespace resbed
