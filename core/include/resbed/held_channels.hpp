/// @file held_channels.hpp
/// The zero-order hold of an agent's sensor channels: each channel keeps its
/// last delivered sample until a new one arrives (a dropped sample leaves the
/// old value in place, the hold of (4.13) under DoS). Pure.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "resbed/agent_algorithm.hpp"

namespace resbed {

class HeldChannels {
 public:
  /// @param sizes  rows of each channel (empty: an agent without a sensor)
  explicit HeldChannels(std::vector<int> sizes);

  /// Starts a step: clears the delivered-now flags, then files the fresh
  /// samples. Throws resbed::Error naming `who` if a sample's channel or size
  /// does not fit.
  void file(const std::vector<MeasurementSample>& samples, const std::string& who);

  int channel_count() const { return static_cast<int>(sizes_.size()); }
  const std::vector<int>& sizes() const { return sizes_; }
  /// m: the stacked size.
  int total_size() const { return total_; }
  /// Channel c was delivered in the current step.
  bool delivered_now(int c) const { return now_[static_cast<std::size_t>(c)]; }
  /// Every channel has been delivered at least once (false without channels).
  bool complete() const { return complete_; }
  /// The held value of channel c (zeros before its first delivery).
  const Eigen::VectorXd& held(int c) const { return held_[static_cast<std::size_t>(c)]; }
  /// The held channels stacked in channel order. @pre complete().
  const Eigen::VectorXd& stacked() const { return stacked_; }

 private:
  std::vector<int> sizes_;
  int total_ = 0;
  std::vector<Eigen::VectorXd> held_;
  std::vector<bool> now_, ever_;
  bool complete_ = false;
  Eigen::VectorXd stacked_;
};

}  // namespace resbed
