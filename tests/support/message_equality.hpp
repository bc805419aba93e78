/// @file message_equality.hpp
/// Field-by-field equality of two samples (transport tests).
#pragma once

#include <gtest/gtest.h>

#include <type_traits>
#include <variant>

#include "resbed/transport.hpp"

namespace resbed::test_support {

/// Expects `got` to be the same alternative as `sent` with every field equal.
inline void expect_messages_equal(const AnyMessage& sent, const AnyMessage& got) {
  ASSERT_EQ(sent.index(), got.index());
  std::visit(
      [&](const auto& s) {
        using Msg = std::decay_t<decltype(s)>;
        const Msg& g = std::get<Msg>(got);
        EXPECT_EQ(s.header.step, g.header.step);
        EXPECT_EQ(s.header.sim_time, g.header.sim_time);
        EXPECT_EQ(s.header.sender, g.header.sender);
        EXPECT_EQ(s.header.delivery_step, g.header.delivery_step);
        if constexpr (std::is_same_v<Msg, Measurement>) {
          EXPECT_EQ(s.sensor, g.sensor);
          EXPECT_EQ(s.channel, g.channel);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, AgentMessage>) {
          EXPECT_EQ(s.receiver, g.receiver);
          EXPECT_EQ(s.kind, g.kind);
          EXPECT_EQ(s.acked_step, g.acked_step);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, Actuation>) {
          EXPECT_EQ(s.channel, g.channel);
          EXPECT_EQ(s.values, g.values);
        } else if constexpr (std::is_same_v<Msg, StepCommand>) {
          EXPECT_EQ(s.stop, g.stop);
        } else if constexpr (std::is_same_v<Msg, StepAck>) {
          EXPECT_EQ(s.sent, g.sent);
        } else if constexpr (std::is_same_v<Msg, DeliveryReport>) {
          EXPECT_EQ(s.receiver, g.receiver);
          EXPECT_EQ(s.measurements, g.measurements);
          EXPECT_EQ(s.messages, g.messages);
          EXPECT_EQ(s.actuations, g.actuations);
        } else if constexpr (std::is_same_v<Msg, Ready>) {
          EXPECT_EQ(s.role, g.role);
        }
      },
      sent);
}

}  // namespace resbed::test_support
