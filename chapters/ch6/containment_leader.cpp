#include "chapters/ch6/containment_leader.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "resbed/errors.hpp"
#include "resbed/ode_system.hpp"

namespace resbed::ch6 {

namespace {

class LeaderOde final : public OdeSystem {
 public:
  explicit LeaderOde(const LeaderReference& r) : r_(r) {}
  int size() const override { return 2 * r_.q(); }
  void rhs(double t, const Eigen::VectorXd& x, Eigen::VectorXd& xdot) const override {
    const int q = r_.q();
    xdot.head(q) = x.tail(q);
    xdot.tail(q) = r_.value(t) - 2.0 * x.tail(q) - x.head(q);
  }

 private:
  const LeaderReference& r_;
};

}  // namespace

Eigen::VectorXd LeaderReference::value(double t) const {
  Eigen::VectorXd r(q());
  for (int c = 0; c < q(); ++c)
    r[c] = amplitude[static_cast<size_t>(c)] * std::sin(frequency[static_cast<size_t>(c)] * t + phase[static_cast<size_t>(c)]);
  return r;
}

LeaderReference thesis_leader_reference(int leader) {
  constexpr double pi = std::numbers::pi;
  switch (leader) {
    case 4: return {{1.0, 1.0}, {0.3, 0.3}, {0.0, 0.5 * pi}};
    case 5: return {{1.4, 1.0}, {0.3, 0.3}, {0.15 * pi, 0.65 * pi}};
    case 6: return {{1.6, 1.6}, {0.3, 0.3}, {0.0, 0.5 * pi}};
    default: throw Error("thesis_leader_reference: §6.5 has leaders 4-6, not " + std::to_string(leader));
  }
}

Eigen::VectorXd leader_initial_state(const LeaderReference& reference, LeaderStart start) {
  const int q = reference.q();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * q);
  if (start == LeaderStart::kSteadyState) {
    for (int c = 0; c < q; ++c) {
      const double w = reference.frequency[static_cast<size_t>(c)];
      const double gain = 1.0 / (1.0 + w * w), shift = -2.0 * std::atan(w);
      const double angle = reference.phase[static_cast<size_t>(c)] + shift;
      x[c] = reference.amplitude[static_cast<size_t>(c)] * gain * std::sin(angle);
      x[q + c] = reference.amplitude[static_cast<size_t>(c)] * gain * w * std::cos(angle);
    }
  }
  return x;
}

ContainmentLeader::ContainmentLeader(int agent, LeaderReference reference, double lambda, double sigma,
                                     EventTrigger::Mode mode, LeaderStart start, const IntegratorSpec& integrator)
    : agent_(agent),
      reference_(std::move(reference)),
      trigger_(lambda, sigma, mode),
      integrator_(2 * std::max(1, reference_.q()), integrator) {
  const size_t q = reference_.amplitude.size();
  if (q < 1 || reference_.frequency.size() != q || reference_.phase.size() != q)
    throw Error("ContainmentLeader " + std::to_string(agent) + ": reference needs q >= 1 equal-size lists");
  x_ = leader_initial_state(reference_, start);
  integrator_.reset(0.0, x_);
}

Eigen::VectorXd ContainmentLeader::psi_rate() const { return reference_.value(t_) - output() - output_rate(); }

void ContainmentLeader::sample(double t) {
  if (std::abs(t - t_) > 1e-12 * std::max(1.0, std::abs(t)))
    throw Error("leader " + std::to_string(agent_) + ": sample at t = " + std::to_string(t) + " but at " +
                std::to_string(t_));
  trigger_.decide(t, psi(), psi_rate());
  sampled_ = true;
}

std::optional<Eigen::VectorXd> ContainmentLeader::transmission() const {
  if (!sampled_ || !trigger_.last_was_event()) return std::nullopt;
  return trigger_.transmitted();
}

void ContainmentLeader::advance(double t_next) {
  if (!(t_next > t_)) throw Error("leader " + std::to_string(agent_) + ": advance must move forward in time");
  const LeaderOde ode(reference_);
  try {
    integrator_.advance_to(ode, t_next, x_);  // smooth input: the BDF history is kept
  } catch (const SolverError& e) {
    throw SolverError("leader " + std::to_string(agent_) + " while integrating to t = " + std::to_string(t_next) +
                      " s: " + e.what());
  }
  t_ = t_next;
  sampled_ = false;
}

}  // namespace resbed::ch6
