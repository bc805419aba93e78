#include "authentication_restart.hpp"

#include "resbed/transport.hpp"

namespace resbed {

std::set<std::string> never_authenticated_in(const std::string& failure, const std::vector<std::string>& child_messages) {
  std::set<std::string> names;
  for (std::string& name : participants_never_authenticated(failure)) names.insert(std::move(name));
  for (const std::string& message : child_messages)
    for (std::string& name : participants_never_authenticated(message)) names.insert(std::move(name));
  return names;
}

bool start_again(const AttemptEnd& end) {
  return end.secured && end.spawned && !end.barrier_passed && !end.interrupted && !end.process_stopped &&
         !end.never_authenticated.empty() && end.attempt < end.attempts_allowed;
}

}  // namespace resbed
