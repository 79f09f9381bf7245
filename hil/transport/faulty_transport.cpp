// SPDX-License-Identifier: Apache-2.0
// faulty_transport.cpp — the fault-injection decorator (faulty_transport.hpp).
#include "cabsusp/hil/faulty_transport.hpp"

#include <algorithm>

namespace cabsusp::hil {

namespace {
bool is_data11(const cs_can_frame_t& f) {
  return (f.flags & (CS_CAN_FLAG_EFF | CS_CAN_FLAG_ERR | CS_CAN_FLAG_RTR)) == 0U;
}
}  // namespace

FaultyTransport::FaultyTransport(Transport& inner, std::vector<FaultRule> plan, Direction dir)
    : inner_(inner), plan_(std::move(plan)), dir_(dir) {
  for (const FaultRule& r : plan_) {
    rng_.emplace_back(r.seed);
  }
}

FaultyTransport::FaultyTransport(std::unique_ptr<Transport> inner, std::vector<FaultRule> plan,
                                 Direction dir)
    : owned_(std::move(inner)), inner_(*owned_), plan_(std::move(plan)), dir_(dir) {
  for (const FaultRule& r : plan_) {
    rng_.emplace_back(r.seed);
  }
}

std::string FaultyTransport::name() const { return inner_.name(); }

bool FaultyTransport::hits(std::size_t k, std::uint64_t index) {
  const FaultRule& r = plan_[k];
  bool hit = false;
  if (r.fault == Fault::stop) {
    hit = index >= r.from && (index - r.from) < r.count;
  }
  if (std::find(r.at.begin(), r.at.end(), index) != r.at.end()) {
    hit = true;
  }
  if (r.probability > 0.0) {
    // one draw per frame of the ID, whether or not an index already hit
    const double u = static_cast<double>(rng_[k]() >> 11) * (1.0 / 9007199254740992.0);
    if (u < r.probability) {
      hit = true;
    }
  }
  return hit;
}

void FaultyTransport::apply(const cs_can_frame_t& f, std::vector<cs_can_frame_t>& out) {
  // Held frames age by one for every frame that passes (whatever happens to it).
  std::vector<cs_can_frame_t> released;
  for (auto it = held_.begin(); it != held_.end();) {
    if (--it->remaining == 0U) {
      released.push_back(it->frame);
      it = held_.erase(it);
    } else {
      ++it;
    }
  }
  const Fault* fault = nullptr;
  const FaultRule* rule = nullptr;
  FaultCounters* c = nullptr;
  if (is_data11(f)) {
    const std::uint64_t index = index_[f.id]++;
    c = &per_id_[f.id];
    for (std::size_t k = 0; k < plan_.size(); ++k) {
      if (plan_[k].id == f.id && hits(k, index) && fault == nullptr) {
        fault = &plan_[k].fault;
        rule = &plan_[k];
      }
    }
  }
  auto count = [&](std::uint64_t FaultCounters::*field, std::uint64_t n) {
    total_.*field += n;
    if (c != nullptr) {
      (*c).*field += n;
    }
  };
  if (fault == nullptr) {
    out.push_back(f);
    count(&FaultCounters::passed, 1);
  } else {
    switch (*fault) {
      case Fault::drop:
        count(&FaultCounters::dropped, 1);
        break;
      case Fault::stop:
        count(&FaultCounters::stopped, 1);
        break;
      case Fault::corrupt: {
        cs_can_frame_t g = f;
        const unsigned bit = rule->bit % 64U;
        g.data[bit / 8U] = static_cast<std::uint8_t>(g.data[bit / 8U] ^ (1U << (bit % 8U)));
        if (rule->seal) {
          cs_frame_seal(&g);
        }
        out.push_back(g);
        count(&FaultCounters::corrupted, 1);
        break;
      }
      case Fault::duplicate:
        out.push_back(f);
        out.push_back(f);
        count(&FaultCounters::passed, 1);
        count(&FaultCounters::duplicated, 1);
        break;
      case Fault::delay:
        if (rule->delay_frames == 0U) {
          out.push_back(f);
        } else {
          held_.push_back(Held{f, rule->delay_frames});
        }
        count(&FaultCounters::delayed, 1);
        break;
    }
  }
  out.insert(out.end(), released.begin(), released.end());
}

void FaultyTransport::send(const cs_can_frame_t& frame) {
  if (dir_ != Direction::send) {
    inner_.send(frame);
    return;
  }
  std::vector<cs_can_frame_t> out;
  {
    std::lock_guard<std::mutex> lock(mu_);
    apply(frame, out);
    // sent under the lock, so concurrent senders keep the decided order
    for (const cs_can_frame_t& f : out) {
      inner_.send(f);
    }
  }
}

std::optional<cs_can_frame_t> FaultyTransport::receive(std::chrono::nanoseconds timeout) {
  if (dir_ != Direction::receive) {
    return inner_.receive(timeout);
  }
  // capped at a day: now() + nanoseconds::max() would overflow the clock
  const auto deadline = std::chrono::steady_clock::now() +
                        std::min(timeout, std::chrono::nanoseconds(std::chrono::hours(24)));
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      if (!rx_ready_.empty()) {
        cs_can_frame_t f = rx_ready_.front();
        rx_ready_.pop_front();
        return f;
      }
    }
    const auto now = std::chrono::steady_clock::now();
    const auto left = deadline > now ? std::chrono::duration_cast<std::chrono::nanoseconds>(
                                           deadline - now)
                                     : std::chrono::nanoseconds::zero();
    std::optional<cs_can_frame_t> f = inner_.receive(left);
    if (!f) {
      return std::nullopt;
    }
    std::vector<cs_can_frame_t> out;
    std::lock_guard<std::mutex> lock(mu_);
    apply(*f, out);
    rx_ready_.insert(rx_ready_.end(), out.begin(), out.end());
  }
}

void FaultyTransport::flush() {
  std::lock_guard<std::mutex> lock(mu_);
  for (const Held& h : held_) {
    if (dir_ == Direction::send) {
      inner_.send(h.frame);
    } else {
      rx_ready_.push_back(h.frame);
    }
  }
  held_.clear();
}

FaultCounters FaultyTransport::counters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return total_;
}

FaultCounters FaultyTransport::counters(std::uint32_t id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = per_id_.find(id);
  return it == per_id_.end() ? FaultCounters{} : it->second;
}

}  // namespace cabsusp::hil
