/// @file three_stage_estimator.cpp
#include "chapters/ch3/three_stage_estimator.hpp"

#include <cmath>

#include "resbed/errors.hpp"

namespace resbed {

namespace {
void shape(const Eigen::MatrixXd& M, Eigen::Index r, Eigen::Index c, const std::string& what, int agent) {
  if (M.rows() != r || M.cols() != c)
    throw Error("ThreeStageEstimator(agent " + std::to_string(agent) + "): " + what + " must be " + std::to_string(r) +
                "x" + std::to_string(c) + ", got " + std::to_string(M.rows()) + "x" + std::to_string(M.cols()));
}
}  // namespace

ThreeStageEstimator::ThreeStageEstimator(const Ch3AgentModel& model, const ThreeStageSpec& spec,
                                         const AgentSetup& setup)
    : SampledAgent(setup, model.nx(), "ThreeStageEstimator(agent " + std::to_string(setup.id) + ")"),
      md_(model),
      spec_(spec) {
  const int nx = md_.nx(), m = md_.m(), p = md_.p(), nf = md_.nf(), id = md_.agent;
  if (measurement_size() != m) throw Error("ThreeStageEstimator: the agent's channels do not match its sensor");
  if (spec.K.size() == 0 || spec.Kn.size() == 0 || !(spec.threshold > 0))
    throw Error("ThreeStageEstimator(agent " + std::to_string(id) +
                "): no designed gains/threshold; run `resbed design SCENARIO --out FILE` and set gains_file: FILE");
  shape(spec.K, nx, m, "K", id);
  shape(spec.M, nx, nx, "M", id);
  shape(spec.L, p, m, "L", id);
  shape(spec.Kn, nx, m, "Kn", id);
  shape(spec.Mn, nx, nx, "Mn", id);
  shape(spec.J, nf, m, "J", id);
  if (!(spec.threshold > 0) || !(spec.switch_window > 0) || spec.substeps < 1)
    throw Error("ThreeStageEstimator: threshold, switch_window must be > 0, substeps >= 1");
  x_ = spec.x0.size() ? spec.x0 : Eigen::VectorXd::Zero(nx);
  d_ = spec.d0.size() ? spec.d0 : Eigen::VectorXd::Zero(p);
  f_ = Eigen::VectorXd::Zero(nf);
  if (x_.size() != nx || d_.size() != p) throw Error("ThreeStageEstimator: x0 / d0 have the wrong size");
  window_len_ = static_cast<size_t>(std::max<long long>(1, std::llround(spec.switch_window / h())));
  z_.resize(nx + p + nf);
  z_ << x_, d_, f_;
}

Eigen::VectorXd ThreeStageEstimator::innovation(double t_sample) const {
  Eigen::VectorXd delta = measurement() - md_.C * x_ - md_.D1 * d_ - md_.Hh(x_, t_sample);
  if (stage_ >= 2) delta -= md_.D2 * f_;
  return delta;
}

Eigen::VectorXd ThreeStageEstimator::derivative(double t, const Eigen::VectorXd& s, double t_sample) const {
  const int nx = md_.nx(), p = md_.p(), nf = md_.nf();
  const Eigen::VectorXd x = s.head(nx), d = s.segment(nx, p), f = s.tail(nf);
  const bool late = stage_ >= 2;
  Eigen::VectorXd ds = Eigen::VectorXd::Zero(s.size());
  Eigen::VectorXd dx = md_.A * x + md_.Gg(x, t);
  Eigen::VectorXd cons = Eigen::VectorXd::Zero(nx);
  for (const auto& [j, nb] : neighbours())
    if (nb.value) cons += nb.a * (x - *nb.value);
  dx += (late ? spec_.Mn : spec_.M) * cons;
  Eigen::VectorXd dd = md_.S * d;
  if (has_measurement()) {
    Eigen::VectorXd delta = measurement() - md_.C * x - md_.D1 * d - md_.Hh(x, t_sample);
    if (late) delta -= md_.D2 * f;
    dx += (late ? spec_.Kn : spec_.K) * delta;
    if (!late) dd += spec_.L * delta;
    if (late && alarm_) ds.tail(nf) = spec_.J * delta;
  }
  ds.head(nx) = dx;
  ds.segment(nx, p) = dd;
  return ds;
}

void ThreeStageEstimator::set_state(const Eigen::VectorXd& s) {
  const int nx = md_.nx(), p = md_.p(), nf = md_.nf();
  x_ = s.head(nx);
  d_ = s.segment(nx, p);
  f_ = s.tail(nf);
  z_ = s;
}

void ThreeStageEstimator::on_sample(uint32_t k, double) {
  k_ = k;
  if (!has_measurement()) return;
  const double t = k_ * h();
  residue_ = (spec_.M2 * innovation(t)).norm();
  if (stage_ == 1) {
    window_.push_back(residue_ * residue_);
    window_sum_ += residue_ * residue_;
    if (window_.size() > window_len_) {
      window_sum_ -= window_.front();
      window_.pop_front();
    }
    rms_ = std::sqrt(std::max(0.0, window_sum_) / static_cast<double>(window_.size()));
    if (window_.size() == window_len_ && t >= spec_.switch_min_time - 1e-9 * h() && rms_ <= spec_.switch_level) {
      stage_ = 2;  // (3.24): chi = xhat, d^n = dhat, fhat = 0 (f_ is zero until the switch)
      switch_time_ = t;
      residue_ = (spec_.M2 * innovation(t)).norm();
    }
  }
  if (stage_ >= 2) {
    const bool exceed = residue_ > spec_.threshold;
    if (exceed) last_exceed_ = t;
    const bool now = exceed || (spec_.alarm_hold > 0 && t - last_exceed_ <= spec_.alarm_hold + 1e-9 * h());
    if (now && !alarm_) onsets_.push_back(t);
    alarm_ = now;
    stage_ = alarm_ ? 3 : 2;
  }
}

void ThreeStageEstimator::advance(uint32_t k) {
  if (k != k_) throw Error("ThreeStageEstimator: advance(" + std::to_string(k) + ") at sample " + std::to_string(k_));
  const double t = k * h();
  Eigen::VectorXd s(z_.size());
  s << x_, d_, f_;
  set_state(rk4([&](double tt, const Eigen::VectorXd& ss) { return derivative(tt, ss, t); }, t, s, h(), spec_.substeps));
  k_ = k + 1;
}

std::vector<InternalColumn> ThreeStageEstimator::internal_columns() const {
  std::vector<InternalColumn> n{{"residue", InternalRole::kSignal, ""},
                                {"threshold", InternalRole::kThreshold, "residue"},
                                {"alarm", InternalRole::kFlag, "threshold"},
                                {"stage", InternalRole::kLevel, ""},
                                {"residue_rms", InternalRole::kSignal, ""}};
  for (int i = 1; i <= md_.nf(); ++i) n.push_back({"f_hat" + std::to_string(i), InternalRole::kSignal, ""});
  for (int i = 1; i <= md_.m(); ++i) n.push_back({"bias_hat" + std::to_string(i), InternalRole::kSignal, ""});
  return n;
}

Eigen::VectorXd ThreeStageEstimator::internals() const {
  Eigen::VectorXd v(5 + md_.nf() + md_.m());
  v << residue_, spec_.threshold, alarm_ ? 1.0 : 0.0, static_cast<double>(stage_), rms_, f_, md_.D2 * f_;
  return v;
}

nlohmann::json ThreeStageEstimator::final_stats() const {
  nlohmann::json j;
  j["stage_switch_s"] = switch_time_ ? nlohmann::json(*switch_time_) : nlohmann::json(nullptr);
  j["detection_times_s"] = onsets_;
  j["f_hat_final"] = std::vector<double>(f_.data(), f_.data() + f_.size());
  const Eigen::VectorXd b = md_.D2 * f_;
  j["bias_hat_final"] = std::vector<double>(b.data(), b.data() + b.size());
  j["epsilon"] = spec_.epsilon;
  j["beta"] = spec_.threshold;
  j["final_stage"] = stage_;
  return j;
}

}  // namespace resbed
