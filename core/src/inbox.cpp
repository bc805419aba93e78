#include "resbed/transport.hpp"

#include <cctype>

#include "resbed/errors.hpp"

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
  ready_.wait_until(lock, deadline, [&] { return !queue_.empty() || closed_ || failure_; });
  if (failure_) std::rethrow_exception(failure_);
  if (queue_.empty()) return std::nullopt;
  Received front = std::move(queue_.front());
  queue_.pop_front();
  return front;
}

void Inbox::fail(std::exception_ptr failure) {
  {
    std::lock_guard lock(mutex_);
    if (!failure_) failure_ = std::move(failure);
  }
  ready_.notify_all();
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
void Transport::set_handler(Handler handler, FailureHandler on_failure) {
  std::lock_guard lock(handler_mutex_);
  failure_handler_ = std::move(on_failure);
  if (handler && failure_handler_ && refusal_) failure_handler_(refusal_);
  if (handler)
    while (std::optional<Received> queued = inbox_.pop_until(std::chrono::steady_clock::time_point::min())) handler(*queued);
  handler_ = std::move(handler);
}

void Transport::deliver(Received received) {
  {
    std::lock_guard lock(handler_mutex_);
    if (handler_) {
      handler_(received);
      return;
    }
  }
  inbox_.push(std::move(received));
}

void Transport::refuse(std::exception_ptr failure) {
  std::lock_guard lock(handler_mutex_);
  if (refusal_) return;  // the first refusal is the one to report
  refusal_ = failure;
  if (handler_ && failure_handler_)
    failure_handler_(failure);
  else
    inbox_.fail(failure);
}

void Transport::deliver_from(const TopicKey& topic, Received received, const WriterIdentity& writer) {
  if (!writer_rule_) {
    deliver(std::move(received));
    return;
  }
  const std::string expected = writer_rule_(topic, received.message);
  const uint32_t step = std::visit([](const auto& m) { return m.header.step; }, received.message);
  const auto refusal = [&](const std::string& why) {
    return std::make_exception_ptr(TransportError(backend_name() + ": topic '" + topic_name(topic) + "': step " + std::to_string(step) +
                                                  ": a sample from foreign writer " + writer.guid + " (" + why +
                                                  "): refused, the run is not trusted any more"));
  };
  if (writer.participant != expected) {
    refuse(refusal(writer.participant.empty() ? "a participant that announced no name, not '" + expected + "'"
                                              : "participant '" + writer.participant + "', not '" + expected + "'"));
    return;
  }
  {
    std::lock_guard lock(writers_mutex_);
    const auto [it, inserted] = writers_.try_emplace({topic, expected}, writer.guid);
    if (!inserted && it->second != writer.guid) {
      // Which of the two is the impostor a name cannot tell: the first to
      // write may be either (docs/security.md "Impostor blame").
      refuse(std::make_exception_ptr(TransportError(
          backend_name() + ": topic '" + topic_name(topic) + "': step " + std::to_string(step) +
          ": a sample from a second writer that calls itself '" + expected + "', " + writer.guid +
          "; its first writer is " + it->second +
          ": one of the two is an impostor (without DDS Security a name is only what a participant announces): "
          "refused, the run is not trusted any more")));
      return;
    }
  }
  deliver(std::move(received));
}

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

std::vector<std::string> participants_never_authenticated(const std::string& text) {
  std::vector<std::string> names;
  const std::string marker = kAuthenticationNeverCompleted;
  auto is_name_char = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '-' || c == '.' || c == '_';
  };
  for (std::size_t at = text.find(marker); at != std::string::npos; at = text.find(marker, at)) {
    at += marker.size();
    for (;;) {
      std::size_t end = at;
      while (end < text.size() && is_name_char(text[end])) ++end;
      if (end == at) break;
      names.push_back(text.substr(at, end - at));
      if (text.compare(end, 2, ", ") != 0) break;
      at = end + 2;
    }
  }
  return names;
}

}  // namespace resbed
