// SPDX-License-Identifier: Apache-2.0
// timespec_ns.hpp — struct timespec arithmetic in nanoseconds, for the nodes' real-time loops.
#ifndef CABSUSP_HIL_TIMESPEC_NS_HPP
#define CABSUSP_HIL_TIMESPEC_NS_HPP

#include <time.h>

namespace cabsusp::hil {

inline struct timespec mono_now() {
  struct timespec ts {};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts;
}

// t + ns, ns of either sign.
inline struct timespec add_ns(struct timespec t, long long ns) {
  long long total = static_cast<long long>(t.tv_nsec) + ns;
  t.tv_sec += static_cast<time_t>(total / 1000000000LL);
  total %= 1000000000LL;
  if (total < 0) {
    total += 1000000000LL;
    t.tv_sec -= 1;
  }
  t.tv_nsec = static_cast<long>(total);
  return t;
}

inline long long diff_ns(const struct timespec& a, const struct timespec& b) {  // a - b
  return (static_cast<long long>(a.tv_sec) - b.tv_sec) * 1000000000LL + (a.tv_nsec - b.tv_nsec);
}

}  // namespace cabsusp::hil

#endif
