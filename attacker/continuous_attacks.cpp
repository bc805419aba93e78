/// @file continuous_attacks.cpp
#include "attacker/continuous_attacks.hpp"

#include <map>
#include <optional>
#include <set>

#include "resbed/errors.hpp"
#include "resbed/rng.hpp"
#include "resbed/time_expression.hpp"

namespace resbed {

namespace {

class ContinuousAttackBase : public ContinuousAttack {
 public:
  explicit ContinuousAttackBase(const AttackSetup& setup)
      : name_(setup.name), kind_(setup.kind), target_(setup.target), windows_(setup.windows.windows()) {}
  const std::string& name() const override { return name_; }
  std::string kind() const override { return kind_; }
  bool targets(const LinkId& link, int channel) const override { return target_.matches(link, channel); }
  const std::vector<std::pair<double, double>>& windows() const override { return windows_; }

 protected:
  std::string name_, kind_;
  AttackTarget target_;
  std::vector<std::pair<double, double>> windows_;
};

/// u_e -> δ u_e on the listed elements (all if none).
class ContinuousActuatorFault final : public ContinuousAttackBase {
 public:
  ContinuousActuatorFault(const ActuatorFaultAttackSpec& spec, const AttackSetup& setup)
      : ContinuousAttackBase(setup), delta_(spec.delta), elements_(spec.elements) {
    if (delta_ == 0.0) throw Error("attack '" + name_ + "': delta must be non-zero");
  }
  bool acts_on_signals() const override { return true; }
  void apply_to_signal(double, Eigen::VectorXd& values, Eigen::VectorXd& scale) const override {
    scale = Eigen::VectorXd::Ones(values.size());
    if (elements_.empty()) {
      values *= delta_;
      scale.setConstant(delta_);
      return;
    }
    for (int e : elements_)
      if (e >= 0 && e < values.size()) {
        values[e] *= delta_;
        scale[e] = delta_;
      }
  }
  bool acts_on_transmissions() const override { return false; }
  bool apply_to_transmission(double, Eigen::VectorXd&) const override { return true; }

 private:
  double delta_;
  std::vector<int> elements_;
};

/// y + b, y + f(t), s y or v, elementwise.
class ContinuousInjection final : public ContinuousAttackBase {
 public:
  using Mode = FdiMode;
  ContinuousInjection(FdiMode mode, double value, const std::string& signal, const AttackSetup& setup)
      : ContinuousAttackBase(setup), mode_(mode), value_(value) {
    if (mode_ == Mode::kSignal) signal_.emplace(signal);
  }
  bool acts_on_signals() const override { return true; }
  void apply_to_signal(double t, Eigen::VectorXd& values, Eigen::VectorXd& scale) const override {
    scale = Eigen::VectorXd::Ones(values.size());
    switch (mode_) {
      case Mode::kScale:
        values *= value_;
        scale.setConstant(value_);
        break;
      case Mode::kValue:
        values.setConstant(value_);
        scale.setZero();
        break;
      case Mode::kBias: values.array() += value_; break;
      case Mode::kSignal: values.array() += (*signal_)(t); break;
    }
  }
  bool acts_on_transmissions() const override { return true; }
  bool apply_to_transmission(double t, Eigen::VectorXd& values) const override {
    Eigen::VectorXd scale;
    apply_to_signal(t, values, scale);
    return true;
  }

 private:
  Mode mode_ = Mode::kSignal;
  double value_;
  std::optional<TimeExpression> signal_;
};

/// Drops transmissions inside its windows.
class ContinuousDenial final : public ContinuousAttackBase {
 public:
  ContinuousDenial(const DosAttackSpec& spec, const AttackSetup& setup)
      : ContinuousAttackBase(setup), probability_(spec.probability), seed_(setup.seed) {}
  bool acts_on_signals() const override { return false; }
  void apply_to_signal(double, Eigen::VectorXd&, Eigen::VectorXd& scale) const override { scale.resize(0); }
  bool acts_on_transmissions() const override { return true; }
  bool apply_to_transmission(double, Eigen::VectorXd&) const override {
    if (probability_ >= 1.0) return false;
    Rng rng(derive_seed(seed_, std::to_string(count_++)));
    return !(rng.uniform01() < probability_);
  }

 private:
  double probability_;
  uint64_t seed_;
  mutable uint64_t count_ = 0;  ///< transmissions seen while active (the order is deterministic)
};

}  // namespace

std::unique_ptr<ContinuousAttack> continuous_actuator_fault(const ActuatorFaultAttackSpec& spec, const AttackSetup& setup) {
  return std::make_unique<ContinuousActuatorFault>(spec, setup);
}

std::unique_ptr<ContinuousAttack> continuous_injection(FdiMode mode, double value, const std::string& signal,
                                                       const AttackSetup& setup) {
  return std::make_unique<ContinuousInjection>(mode, value, signal, setup);
}

std::unique_ptr<ContinuousAttack> continuous_denial(const DosAttackSpec& spec, const AttackSetup& setup) {
  return std::make_unique<ContinuousDenial>(spec, setup);
}

}  // namespace resbed
