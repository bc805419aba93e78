/// @file message_equality.hpp
/// Field-by-field equality of resbed messages for the transport tests, along
/// the messages' field lists (messages.hpp), so it covers every field the
/// backends convert. gtest EXPECTs: a mismatch names the field's path
/// (`measurements[1].header.sim_time`). Doubles compare by their bits, so
/// -0.0 against 0.0 is a mismatch.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "resbed/message_fields.hpp"
#include "resbed/transport.hpp"

namespace resbed::test_support {

inline std::vector<uint64_t> bits_of(const std::vector<double>& values) {
  std::vector<uint64_t> bits;
  for (double v : values) bits.push_back(std::bit_cast<uint64_t>(v));
  return bits;
}

template <HasMessageFields Message>
void expect_fields_equal(const Message& sent, const Message& got, const std::string& path = "") {
  for_each_field_pair(sent, got, [&](const char* name, const auto& s, const auto& g) {
    using T = std::remove_cvref_t<decltype(s)>;
    const std::string where = path + name;
    if constexpr (HasMessageFields<T>) {
      expect_fields_equal(s, g, where + ".");
    } else if constexpr (VectorOfMessages<T>) {
      ASSERT_EQ(s.size(), g.size()) << where;
      for (std::size_t i = 0; i < s.size(); ++i) expect_fields_equal(s[i], g[i], where + "[" + std::to_string(i) + "].");
    } else if constexpr (std::is_same_v<T, double>) {
      EXPECT_EQ(std::bit_cast<uint64_t>(s), std::bit_cast<uint64_t>(g)) << where << ": " << s << " against " << g;
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      EXPECT_EQ(bits_of(s), bits_of(g)) << where;
    } else {
      EXPECT_EQ(s, g) << where;
    }
  });
}

inline void expect_messages_equal(const AnyMessage& sent, const AnyMessage& got) {
  ASSERT_EQ(sent.index(), got.index());
  std::visit(
      [&](const auto& s) {
        using Message = std::decay_t<decltype(s)>;
        expect_fields_equal(s, std::get<Message>(got));
      },
      sent);
}

}  // namespace resbed::test_support
