#include "resbed/held_channels.hpp"

#include <algorithm>

#include "resbed/errors.hpp"

namespace resbed {

HeldChannels::HeldChannels(std::vector<int> sizes) : sizes_(std::move(sizes)) {
  for (int s : sizes_) {
    if (s < 1) throw Error("HeldChannels: a channel needs at least one entry");
    total_ += s;
    held_.push_back(Eigen::VectorXd::Zero(s));
  }
  now_.assign(sizes_.size(), false);
  ever_.assign(sizes_.size(), false);
}

void HeldChannels::file(const std::vector<MeasurementSample>& samples, const std::string& who) {
  std::fill(now_.begin(), now_.end(), false);
  bool changed = false;
  for (const MeasurementSample& m : samples) {
    if (m.channel < 0 || m.channel >= channel_count() ||
        m.values.size() != sizes_[static_cast<std::size_t>(m.channel)])
      throw RunError(who + ": measurement channel " + std::to_string(m.channel) + " with " +
                     std::to_string(m.values.size()) + " values does not fit the scenario's sensor");
    held_[static_cast<std::size_t>(m.channel)] = m.values;
    now_[static_cast<std::size_t>(m.channel)] = true;
    ever_[static_cast<std::size_t>(m.channel)] = true;
    changed = true;
  }
  if (!changed && complete_) return;
  complete_ = !sizes_.empty() && std::all_of(ever_.begin(), ever_.end(), [](bool b) { return b; });
  if (!complete_) return;
  stacked_.resize(total_);
  Eigen::Index offset = 0;
  for (const Eigen::VectorXd& channel : held_) {
    stacked_.segment(offset, channel.size()) = channel;
    offset += channel.size();
  }
}

}  // namespace resbed
