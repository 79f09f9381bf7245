// SPDX-License-Identifier: Apache-2.0
// socketcan.cpp — raw CAN socket transport (socketcan.hpp).
#include "socketcan.hpp"

#include <cerrno>
#include <cstring>
#include <ctime>

#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>
#include <unistd.h>

namespace cabsusp::hil {

struct can_frame to_can_frame(const cs_can_frame_t& f) {
  struct can_frame c;
  std::memset(&c, 0, sizeof c);
  if ((f.flags & CS_CAN_FLAG_ERR) != 0U) {
    c.can_id = (f.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if ((f.flags & CS_CAN_FLAG_EFF) != 0U) {
    c.can_id = (f.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    c.can_id = f.id & CAN_SFF_MASK;
  }
  if ((f.flags & CS_CAN_FLAG_RTR) != 0U) {
    c.can_id |= CAN_RTR_FLAG;
  }
  c.len = f.len > CAN_MAX_DLEN ? CAN_MAX_DLEN : f.len;
  if ((f.flags & CS_CAN_FLAG_RTR) == 0U) {
    std::memcpy(c.data, f.data, c.len);
  }
  return c;
}

cs_can_frame_t from_can_frame(const struct can_frame& c) {
  cs_can_frame_t f;
  std::memset(&f, 0, sizeof f);
  if ((c.can_id & CAN_ERR_FLAG) != 0U) {
    f.id = c.can_id & CAN_ERR_MASK;
    f.flags = CS_CAN_FLAG_ERR;
  } else if ((c.can_id & CAN_EFF_FLAG) != 0U) {
    f.id = c.can_id & CAN_EFF_MASK;
    f.flags = CS_CAN_FLAG_EFF;
  } else {
    f.id = c.can_id & CAN_SFF_MASK;
  }
  if ((c.can_id & CAN_RTR_FLAG) != 0U) {
    f.flags = static_cast<std::uint8_t>(f.flags | CS_CAN_FLAG_RTR);
  }
  f.len = c.len > CAN_MAX_DLEN ? static_cast<std::uint8_t>(CAN_MAX_DLEN) : c.len;
  if ((f.flags & CS_CAN_FLAG_RTR) == 0U) {
    std::memcpy(f.data, c.data, f.len);
  }
  return f;
}

void SocketCanTransport::raise_error(const char* call, int err) const {
  throw TransportError("socketcan " + ifname_ + ": " + call + ": " + std::strerror(err));
}

SocketCanTransport::SocketCanTransport(const std::string& ifname) : ifname_(ifname) {
  if (ifname.empty() || ifname.size() >= IFNAMSIZ) {
    throw TransportError("socketcan '" + ifname + "': bad interface name");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) {
    raise_error("socket(PF_CAN, SOCK_RAW, CAN_RAW)", errno);
  }
  try {
    const unsigned idx = ::if_nametoindex(ifname.c_str());
    if (idx == 0U) {
      raise_error("if_nametoindex", errno);
    }
    can_err_mask_t err_mask = CAN_ERR_MASK;
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) != 0) {
      raise_error("setsockopt(CAN_RAW_ERR_FILTER)", errno);
    }
    const int on = 1;  // receive timestamps (receive_timed); best effort
    (void)::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
    set_receive_buffer(kDefaultRcvbuf);
    struct sockaddr_can addr;
    std::memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(idx);
    if (::bind(fd_, reinterpret_cast<struct sockaddr*>(&addr), sizeof addr) != 0) {
      raise_error("bind", errno);
    }
  } catch (...) {
    ::close(fd_);
    fd_ = -1;
    throw;
  }
}

int SocketCanTransport::set_receive_buffer(int bytes) {
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &bytes, sizeof bytes) != 0) {
    (void)::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);
  }
  int now = 0;
  socklen_t len = sizeof now;
  (void)::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &now, &len);
  return now;
}

SocketCanTransport::SocketCanTransport(int fd, std::string ifname, WriteFn write_fn)
    : fd_(fd), ifname_(std::move(ifname)), write_(std::move(write_fn)) {}

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) {
    ::close(fd_);
  }
}

void SocketCanTransport::send(const cs_can_frame_t& frame) {
  const struct can_frame c = to_can_frame(frame);
  const auto give_up = std::chrono::steady_clock::now() + enobufs_limit;
  for (;;) {
    const ssize_t n = write_ ? write_(fd_, &c, sizeof c) : ::write(fd_, &c, sizeof c);
    if (n == static_cast<ssize_t>(sizeof c)) {
      ++sent_;
      return;
    }
    if (n >= 0) {
      throw TransportError("socketcan " + ifname_ + ": write: short write of " +
                           std::to_string(n) + " bytes");
    }
    const int err = errno;
    if (err == EINTR) {
      continue;
    }
    if (err != ENOBUFS && err != EAGAIN) {
      raise_error("write", err);
    }
    // The transmit queue is full: wait until the socket is writable again (vcan and
    // most drivers do not signal POLLOUT for a full qdisc, so poll at most 1 ms).
    ++enobufs_retries_;
    if (std::chrono::steady_clock::now() >= give_up) {
      raise_error("write (ENOBUFS for longer than the limit)", err);
    }
    struct pollfd p = {fd_, POLLOUT, 0};
    if (::poll(&p, 1, 1) < 0 && errno != EINTR) {
      raise_error("poll(POLLOUT)", errno);
    }
    if (p.revents & POLLOUT) {
      // writable per the socket buffer; the qdisc may still be full: back off briefly
      struct timespec ts = {0, 100000};
      ::nanosleep(&ts, nullptr);
    }
  }
}

std::optional<cs_can_frame_t> SocketCanTransport::receive(std::chrono::nanoseconds timeout) {
  std::optional<Received> r = receive_timed(timeout);
  if (!r) return std::nullopt;
  return r->frame;
}

std::optional<Transport::Received> SocketCanTransport::receive_timed(std::chrono::nanoseconds timeout) {
  if (timeout < std::chrono::nanoseconds::zero()) {
    timeout = std::chrono::nanoseconds::zero();
  }
  const auto secs = std::chrono::duration_cast<std::chrono::seconds>(timeout);
  struct timespec ts;
  ts.tv_sec = static_cast<time_t>(secs.count());
  ts.tv_nsec = static_cast<long>((timeout - secs).count());
  struct pollfd p = {fd_, POLLIN, 0};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  if (r < 0) {
    if (errno == EINTR) {
      return std::nullopt;
    }
    raise_error("ppoll", errno);
  }
  if (r == 0) {
    return std::nullopt;
  }
  if ((p.revents & (POLLERR | POLLNVAL)) != 0 && (p.revents & POLLIN) == 0) {
    int soerr = 0;
    socklen_t len = sizeof soerr;
    ::getsockopt(fd_, SOL_SOCKET, SO_ERROR, &soerr, &len);
    raise_error("ppoll (socket error)", soerr != 0 ? soerr : EIO);
  }
  struct can_frame c;
  // The kernel's receive timestamp (SO_TIMESTAMP) comes with the frame as ancillary data.
  alignas(struct cmsghdr) char control[CMSG_SPACE(sizeof(struct timeval))];
  struct iovec iov = {&c, sizeof c};
  struct msghdr msg;
  for (;;) {
    std::memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof control;
    const ssize_t n = ::recvmsg(fd_, &msg, 0);
    if (n == static_cast<ssize_t>(sizeof c)) {
      break;
    }
    if (n < 0 && errno == EINTR) {
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      return std::nullopt;
    }
    if (n < 0) {
      raise_error("read", errno);
    }
    if (n == 0) {
      throw TransportError("socketcan " + ifname_ + ": read: end of file");
    }
    throw TransportError("socketcan " + ifname_ + ": read: " + std::to_string(n) +
                         " bytes, not a classic CAN frame");
  }
  ++received_;
  std::int64_t t_us = -1;
  for (struct cmsghdr* cm = CMSG_FIRSTHDR(&msg); cm != nullptr; cm = CMSG_NXTHDR(&msg, cm)) {
    if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SCM_TIMESTAMP) {
      struct timeval tv;
      std::memcpy(&tv, CMSG_DATA(cm), sizeof tv);
      t_us = static_cast<std::int64_t>(tv.tv_sec) * 1000000 + tv.tv_usec;
    }
  }
  if (t_us < 0) {  // no timestamp (not enabled on this socket): now, on the same clock
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    t_us = static_cast<std::int64_t>(ts.tv_sec) * 1000000 + ts.tv_nsec / 1000;
  }
  return Received{from_can_frame(c), t_us};
}

std::unique_ptr<Transport> open_socketcan(const std::string& ifname) {
  return std::make_unique<SocketCanTransport>(ifname);
}

}  // namespace cabsusp::hil
