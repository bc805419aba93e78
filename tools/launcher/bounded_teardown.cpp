#include "bounded_teardown.hpp"

#include <atomic>
#include <cstdio>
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

void close_coordinator_transport(std::unique_ptr<Transport> transport) {
  if (delete_within(std::move(transport), kCoordinatorTeardownLimit)) return;
  std::fprintf(stderr,
               "resbed: the coordinator's DDS participant did not close within %lld s (Fast DDS 2.9.1 can deadlock "
               "removing the participants that just left; docs/failure-modes.md); every output is written, the "
               "launcher ends without it\n",
               static_cast<long long>(kCoordinatorTeardownLimit.count()));
}

int abandoned_teardowns() { return abandoned_transport_deletions.load(); }

}  // namespace resbed
