/// @file match_expectation.hpp
/// MatchExpectation builders for the transport tests: at least n matched
/// remote readers (or writers) on each of `topics`.
#pragma once

#include <vector>

#include "resbed/transport.hpp"

namespace resbed::test_support {

inline MatchExpectation readers_of(const std::vector<TopicKey>& topics, int n) {
  MatchExpectation e;
  for (const TopicKey& t : topics) e.readers_per_written_topic[t] = n;
  return e;
}

inline MatchExpectation writers_of(const std::vector<TopicKey>& topics, int n) {
  MatchExpectation e;
  for (const TopicKey& t : topics) e.writers_per_read_topic[t] = n;
  return e;
}

}  // namespace resbed::test_support
