#include "plant/linear_exosystem/linear_exosystem_spec.hpp"

#include <string>

#include "resbed/errors.hpp"

namespace resbed {

Eigen::MatrixXd SensorSpec::stacked_C() const {
  const Eigen::Index cols = channels.empty() ? 0 : channels.front().C.cols();
  Eigen::MatrixXd C(output_size(), cols);
  Eigen::Index row = 0;
  for (const ChannelSpec& ch : channels) {
    C.middleRows(row, ch.C.rows()) = ch.C;
    row += ch.C.rows();
  }
  return C;
}

Eigen::MatrixXd SensorSpec::stacked_D() const {
  const Eigen::Index cols = channels.empty() ? 0 : channels.front().D.cols();
  Eigen::MatrixXd D = Eigen::MatrixXd::Zero(output_size(), cols);
  Eigen::Index row = 0;
  for (const ChannelSpec& ch : channels) {
    if (ch.D.size() != 0) D.middleRows(row, ch.D.rows()) = ch.D;
    row += ch.C.rows();
  }
  return D;
}

const SensorSpec& LinearExosystemSpec::sensor(int agent) const {
  for (const SensorSpec& s : sensors)
    if (s.agent == agent) return s;
  throw Error("linear_exosystem plant: no sensor for agent " + std::to_string(agent));
}

}  // namespace resbed
