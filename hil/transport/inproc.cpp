// inproc.cpp — the in-process CAN bus (transport.hpp).
//
// One mutex for the bus: a send appends the frame to the queue of every other endpoint
// under it, so every receiver sees the frames of all senders in one global order (the
// order in which the sends took the lock), like arbitration on a wire. Each endpoint has
// its own condition variable; receive() waits on it with the timeout. Queues are
// unbounded (a lockstep loop bounds them by its protocol).
#include <algorithm>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <vector>

#include "cabsusp/hil/transport.hpp"

namespace cabsusp::hil {

namespace {
struct Queue {
  std::deque<cs_can_frame_t> frames;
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
    std::lock_guard<std::mutex> lock(bus_->mu);
    for (Queue* q : bus_->queues) {
      if (q != &queue_) {
        q->frames.push_back(frame);
        q->cv.notify_all();
      }
    }
  }

  std::optional<cs_can_frame_t> receive(std::chrono::nanoseconds timeout) override {
    std::unique_lock<std::mutex> lock(bus_->mu);
    if (queue_.frames.empty() && timeout > std::chrono::nanoseconds::zero()) {
      // wait_for(now + a huge duration) would overflow the clock: cap at a day.
      const auto cap = std::chrono::nanoseconds(std::chrono::hours(24));
      queue_.cv.wait_for(lock, std::min(timeout, cap), [this] { return !queue_.frames.empty(); });
    }
    if (queue_.frames.empty()) {
      return std::nullopt;
    }
    cs_can_frame_t f = queue_.frames.front();
    queue_.frames.pop_front();
    return f;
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
