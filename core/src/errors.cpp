/// @file errors.cpp
/// ScenarioError's message parts (errors.hpp).
#include "resbed/errors.hpp"

#include "resbed/spec/node.hpp"

namespace resbed {

std::string ScenarioError::message_part(const std::string& text, std::size_t max_bytes) {
  return spec::printable(text, max_bytes);
}

}  // namespace resbed
