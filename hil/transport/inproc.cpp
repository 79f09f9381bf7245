// SPDX-License-Identifier: Apache-2.0
// inproc.cpp — the in-process CAN bus (transport.hpp).
//
// One mutex for the bus: a send appends the frame to the queue of every other endpoint
// under it, so every receiver sees the frames of all senders in one global order (the
// order in which the sends took the lock), like arbitration on a wire. Each endpoint has
// its own condition variable; receive() waits on it with the timeout. Queues are
// unbounded (a lockstep loop bounds them by its protocol). Each frame carries the
// steady-clock time it was sent (receive_timed).
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <vector>

#include "cabsusp/hil/transport.hpp"

namespace cabsusp::hil {

namespace {
struct Queue {
  std::deque<Transport::Received> frames;  // with the time each was sent
  std::condition_variable cv;
};
}  // namespace

struct InprocBus::Impl {
  std::mutex mu;
  std::vector<Queue*> queues;  // non-owning: each endpoint owns its queue
};

namespace {

class InprocEndpoint final : public Transport {
 public:
  explicit InprocEndpoint(std::shared_ptr<InprocBus::Impl> bus) : bus_(std::move(bus)) {
    std::lock_guard<std::mutex> lock(bus_->mu);
    bus_->queues.push_back(&queue_);
  }
  ~InprocEndpoint() override {
    std::lock_guard<std::mutex> lock(bus_->mu);
    auto& q = bus_->queues;
    q.erase(std::remove(q.begin(), q.end(), &queue_), q.end());
  }

  void send(const cs_can_frame_t& frame) override {
    const Received r{frame, monotonic_us()};
    std::lock_guard<std::mutex> lock(bus_->mu);
    for (Queue* q : bus_->queues) {
      if (q != &queue_) {
        q->frames.push_back(r);
        q->cv.notify_all();
      }
    }
  }

  std::optional<cs_can_frame_t> receive(std::chrono::nanoseconds timeout) override {
    std::optional<Received> r = receive_timed(timeout);
    if (!r) return std::nullopt;
    return r->frame;
  }

  std::optional<Received> receive_timed(std::chrono::nanoseconds timeout) override {
    std::unique_lock<std::mutex> lock(bus_->mu);
    if (queue_.frames.empty() && timeout > std::chrono::nanoseconds::zero()) {
      // wait_for(now + a huge duration) would overflow the clock: cap at a day.
      const auto cap = std::chrono::nanoseconds(std::chrono::hours(24));
      queue_.cv.wait_for(lock, std::min(timeout, cap), [this] { return !queue_.frames.empty(); });
    }
    if (queue_.frames.empty()) {
      return std::nullopt;
    }
    const Received r = queue_.frames.front();
    queue_.frames.pop_front();
    return r;
  }

  std::string name() const override { return "inproc"; }

 private:
  std::shared_ptr<InprocBus::Impl> bus_;
  Queue queue_;
};

}  // namespace

InprocBus::InprocBus() : impl_(std::make_shared<Impl>()) {}
InprocBus::~InprocBus() = default;

std::unique_ptr<Transport> InprocBus::endpoint() {
  return std::make_unique<InprocEndpoint>(impl_);
}

}  // namespace cabsusp::hil
