#include "bounded_teardown.hpp"

#include <atomic>
#include <future>
#include <thread>

namespace resbed {
namespace {
std::atomic<int> abandoned_transport_deletions{0};
}  // namespace

bool delete_within(std::unique_ptr<Transport> transport, std::chrono::milliseconds limit) {
  if (!transport) return true;
  auto deleted = std::make_shared<std::promise<void>>();
  std::future<void> finished = deleted->get_future();
  std::thread([owned = std::move(transport), deleted]() mutable {
    owned.reset();
    deleted->set_value();
  }).detach();
  if (finished.wait_for(limit) == std::future_status::ready) return true;
  abandoned_transport_deletions.fetch_add(1);
  return false;
}

int abandoned_teardowns() { return abandoned_transport_deletions.load(); }

}  // namespace resbed
