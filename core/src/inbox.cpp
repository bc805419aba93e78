#include "resbed/transport.hpp"

namespace resbed {

void Inbox::push(Received received) {
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(received));
  }
  ready_.notify_one();
}

std::optional<Received> Inbox::pop_until(std::chrono::steady_clock::time_point deadline) {
  std::unique_lock lock(mutex_);
  ready_.wait_until(lock, deadline, [&] { return !queue_.empty() || closed_; });
  if (queue_.empty()) return std::nullopt;
  Received front = std::move(queue_.front());
  queue_.pop_front();
  return front;
}

void Inbox::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
}

std::size_t Inbox::size() const {
  std::lock_guard lock(mutex_);
  return queue_.size();
}

}  // namespace resbed

namespace resbed {
bool Inbox::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}
std::string match_timeout_message(const std::string& backend, const std::string& participant,
                                  std::chrono::milliseconds timeout, const std::vector<EndpointMatch>& endpoints) {
  std::string out = backend + ": participant '" + participant + "' timed out after " + std::to_string(timeout.count()) +
                    " ms waiting for matches:";
  bool first = true;
  for (const EndpointMatch& e : endpoints) {
    if (e.matched >= e.expected) continue;
    out += std::string(first ? " " : "; ") + (e.local_writer ? "writer " : "reader ") + topic_name(e.topic) + ": " +
           std::to_string(e.matched) + " of " + std::to_string(e.expected) + " matched " +
           (e.local_writer ? "readers" : "writers");
    if (!e.note.empty()) out += " (" + e.note + ")";
    first = false;
  }
  return out;
}

}  // namespace resbed
