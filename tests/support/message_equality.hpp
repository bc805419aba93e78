/// @file message_equality.hpp
/// Field-by-field equality of resbed messages for the transport tests
/// (gtest EXPECTs, so a mismatch names the field).
#pragma once

#include <gtest/gtest.h>

#include <type_traits>
#include <variant>

#include "resbed/transport.hpp"

namespace resbed::test_support {

inline void expect_header_eq(const Header& s, const Header& g) {
  EXPECT_EQ(s.step, g.step);
  EXPECT_EQ(s.sim_time, g.sim_time);
  EXPECT_EQ(s.sender, g.sender);
  EXPECT_EQ(s.delivery_step, g.delivery_step);
}

inline void expect_eq(const Measurement& s, const Measurement& g) {
  expect_header_eq(s.header, g.header);
  EXPECT_EQ(s.sensor, g.sensor);
  EXPECT_EQ(s.channel, g.channel);
  EXPECT_EQ(s.values, g.values);
}
inline void expect_eq(const AgentMessage& s, const AgentMessage& g) {
  expect_header_eq(s.header, g.header);
  EXPECT_EQ(s.receiver, g.receiver);
  EXPECT_EQ(s.kind, g.kind);
  EXPECT_EQ(s.acked_step, g.acked_step);
  EXPECT_EQ(s.values, g.values);
}
inline void expect_eq(const Actuation& s, const Actuation& g) {
  expect_header_eq(s.header, g.header);
  EXPECT_EQ(s.channel, g.channel);
  EXPECT_EQ(s.values, g.values);
}
template <class T>
void expect_all_eq(const std::vector<T>& s, const std::vector<T>& g) {
  ASSERT_EQ(s.size(), g.size());
  for (std::size_t i = 0; i < s.size(); ++i) expect_eq(s[i], g[i]);
}

inline void expect_messages_equal(const AnyMessage& sent, const AnyMessage& got) {
  ASSERT_EQ(sent.index(), got.index());
  std::visit(
      [&](const auto& s) {
        using Msg = std::decay_t<decltype(s)>;
        const Msg& g = std::get<Msg>(got);
        expect_header_eq(s.header, g.header);
        if constexpr (std::is_same_v<Msg, StepCommand>) {
          EXPECT_EQ(s.stop, g.stop);
        } else if constexpr (std::is_same_v<Msg, Progress>) {
          EXPECT_EQ(s.waiting, g.waiting);
          EXPECT_EQ(s.deadline_misses, g.deadline_misses);
        } else if constexpr (std::is_same_v<Msg, Ready>) {
          EXPECT_EQ(s.role, g.role);
        } else if constexpr (std::is_same_v<Msg, StepFrame>) {
          EXPECT_EQ(s.receiver, g.receiver);
          expect_all_eq(s.measurements, g.measurements);
          expect_all_eq(s.messages, g.messages);
          expect_all_eq(s.actuations, g.actuations);
        }
      },
      sent);
}

}  // namespace resbed::test_support
