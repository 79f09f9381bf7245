/* SPDX-License-Identifier: Apache-2.0 */
/*
 * vcan_echo: proof that SocketCAN works where it runs (natively or in tools/vcanvm).
 *
 *   vcan_echo [-b] [-w WINDOW] N [IFACE...]        (default IFACE: vcan0)
 *
 * On each interface, opens two raw CAN sockets (AF_CAN, SOCK_RAW, CAN_RAW), sends N frames
 * (standard and extended IDs, every DLC 0..8, patterned data) from one and receives them on
 * the other through the interface's loopback, checking every frame's ID, DLC and payload and
 * their order. The receiver subscribes to error frames (CAN_RAW_ERR_FILTER) and to receive-
 * queue drop counts (SO_RXQ_OVFL). A send that fails with ENOBUFS/EAGAIN (transmit queue
 * full) is retried after draining the receiver. At most WINDOW frames (default 64) are in
 * flight; -b sends everything without waiting (burst, to provoke ENOBUFS on a short queue).
 * Exit status 0 only if all N frames arrive intact on every interface, 1 otherwise, 2 on
 * bad usage or a socket setup error.
 */
#define _DEFAULT_SOURCE 1

#include <errno.h>
#include <limits.h>
#include <net/if.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

struct stats {
    unsigned long sent;
    unsigned long received;
    unsigned long mismatches;
    unsigned long errframes;
    unsigned long enobufs;
    unsigned long dropped;
};

static void expected_frame(unsigned long i, struct can_frame *f)
{
    unsigned k;
    memset(f, 0, sizeof *f);
    if (i % 4u == 3u) {
        f->can_id = (canid_t)((0x1000000ul + i * 7919ul) & CAN_EFF_MASK) | CAN_EFF_FLAG;
    } else {
        f->can_id = (canid_t)((i * 37ul) & CAN_SFF_MASK);
    }
    f->can_dlc = (uint8_t)(i % 9u);
    for (k = 0; k < f->can_dlc; k++) {
        f->data[k] = (uint8_t)((i * 31u + k * 17u) ^ (i >> 8));
    }
    if (f->can_dlc >= 2) {
        f->data[0] = (uint8_t)(i & 0xffu);
        f->data[1] = (uint8_t)((i >> 8) & 0xffu);
    }
}

static int frames_equal(const struct can_frame *a, const struct can_frame *b)
{
    return a->can_id == b->can_id && a->can_dlc == b->can_dlc &&
           memcmp(a->data, b->data, a->can_dlc) == 0;
}

static void print_frame(const char *what, const struct can_frame *f)
{
    unsigned k;
    fprintf(stderr, "  %s: id=%08lx dlc=%u data=", what, (unsigned long)f->can_id,
            (unsigned)f->can_dlc);
    for (k = 0; k < f->can_dlc && k < 8u; k++) {
        fprintf(stderr, "%02x", f->data[k]);
    }
    fputc('\n', stderr);
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static int open_bound(const char *iface, int ifindex)
{
    struct sockaddr_can addr;
    int s = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (s < 0) {
        fprintf(stderr, "vcan_echo: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s\n", strerror(errno));
        return -1;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifindex;
    if (bind(s, (struct sockaddr *)&addr, sizeof addr) < 0) {
        fprintf(stderr, "vcan_echo: bind %s: %s\n", iface, strerror(errno));
        close(s);
        return -1;
    }
    return s;
}

/* Reads one frame from rx. Returns 1 if a frame was read, 0 on timeout, -1 on error. */
static int receive_one(int rx, int timeout_ms, struct can_frame *f, struct stats *st)
{
    struct pollfd pfd;
    struct msghdr msg;
    struct iovec iov;
    union {
        char buf[CMSG_SPACE(sizeof(uint32_t))];
        struct cmsghdr align;
    } ctrl;
    struct cmsghdr *c;
    ssize_t n;
    int r;

    pfd.fd = rx;
    pfd.events = POLLIN;
    pfd.revents = 0;
    r = poll(&pfd, 1, timeout_ms);
    if (r < 0) {
        if (errno == EINTR) {
            return 0;
        }
        fprintf(stderr, "vcan_echo: poll: %s\n", strerror(errno));
        return -1;
    }
    if (r == 0) {
        return 0;
    }
    iov.iov_base = f;
    iov.iov_len = sizeof *f;
    memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl.buf;
    msg.msg_controllen = sizeof ctrl.buf;
    n = recvmsg(rx, &msg, 0);
    if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) {
            return 0;
        }
        fprintf(stderr, "vcan_echo: recvmsg: %s\n", strerror(errno));
        return -1;
    }
    if ((size_t)n != sizeof *f) {
        fprintf(stderr, "vcan_echo: short frame (%ld bytes)\n", (long)n);
        return -1;
    }
    for (c = CMSG_FIRSTHDR(&msg); c != NULL; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL) {
            uint32_t dropped;
            memcpy(&dropped, CMSG_DATA(c), sizeof dropped);
            st->dropped = dropped;
        }
    }
    return 1;
}

static long read_txqueuelen(const char *iface)
{
    char path[128];
    long v = -1;
    FILE *fp;
    snprintf(path, sizeof path, "/sys/class/net/%s/tx_queue_len", iface);
    fp = fopen(path, "r");
    if (fp != NULL) {
        if (fscanf(fp, "%ld", &v) != 1) {
            v = -1;
        }
        fclose(fp);
    }
    return v;
}

/* Returns 0 if all frames arrived intact, 1 on a failed check, 2 on a setup error. */
static int echo_on(const char *iface, unsigned long n, unsigned long window)
{
    struct stats st;
    struct can_frame exp;
    struct can_frame got;
    can_err_mask_t err_mask = CAN_ERR_MASK;
    int one = 1;
    int rcvbuf = 4 * 1024 * 1024;
    int tx;
    int rx;
    int ifindex;
    int status = 0;
    double t0;
    double stuck_since = 0.0;
    char wtxt[24];

    memset(&st, 0, sizeof st);
    ifindex = (int)if_nametoindex(iface);
    if (ifindex == 0) {
        fprintf(stderr, "vcan_echo: no interface %s: %s\n", iface, strerror(errno));
        return 2;
    }
    tx = open_bound(iface, ifindex);
    rx = open_bound(iface, ifindex);
    if (tx < 0 || rx < 0) {
        return 2;
    }
    /* The sender receives nothing; the receiver gets data frames, error frames, drop counts. */
    if (setsockopt(tx, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0) < 0 ||
        setsockopt(rx, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask) < 0 ||
        setsockopt(rx, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0) {
        fprintf(stderr, "vcan_echo: setsockopt: %s\n", strerror(errno));
        return 2;
    }
    if (setsockopt(rx, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) < 0) {
        (void)setsockopt(rx, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf);
    }

    t0 = now_s();
    while (st.received < n) {
        if (st.sent < n && st.sent - st.received < window) {
            ssize_t w;
            expected_frame(st.sent, &exp);
            w = write(tx, &exp, sizeof exp);
            if (w == (ssize_t)sizeof exp) {
                st.sent++;
                stuck_since = 0.0;
                continue;
            }
            if (w < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EINTR)) {
                /* Transmit queue full: drain the receiver a little, then retry the frame. */
                st.enobufs++;
                if (stuck_since == 0.0) {
                    stuck_since = now_s();
                } else if (now_s() - stuck_since > 5.0) {
                    fprintf(stderr, "vcan_echo: %s: write keeps failing: %s\n", iface,
                            strerror(errno));
                    status = 1;
                    break;
                }
            } else {
                fprintf(stderr, "vcan_echo: %s: write: %s\n", iface,
                        w < 0 ? strerror(errno) : "short write");
                status = 1;
                break;
            }
        }
        {
            /* Wait for the next frame: long when nothing more can be sent, short otherwise. */
            int can_send = st.sent < n && st.sent - st.received < window;
            int r = receive_one(rx, can_send ? 1 : 2000, &got, &st);
            if (r < 0) {
                status = 2;
                break;
            }
            if (r == 0) {
                if (!can_send) {
                    fprintf(stderr, "vcan_echo: %s: timeout after 2 s waiting for frame %lu\n",
                            iface, st.received);
                    status = 1;
                    break;
                }
                continue;
            }
            if ((got.can_id & CAN_ERR_FLAG) != 0u) {
                st.errframes++;
                print_frame("error frame", &got);
                continue;
            }
            expected_frame(st.received, &exp);
            if (!frames_equal(&exp, &got)) {
                st.mismatches++;
                if (st.mismatches <= 5u) {
                    fprintf(stderr, "vcan_echo: %s: frame %lu differs\n", iface, st.received);
                    print_frame("expected", &exp);
                    print_frame("received", &got);
                }
            }
            st.received++;
        }
    }
    if (st.mismatches != 0u || st.dropped != 0u || st.received != n) {
        status = status != 0 ? status : 1;
    }
    if (window == ULONG_MAX) {
        snprintf(wtxt, sizeof wtxt, "burst");
    } else {
        snprintf(wtxt, sizeof wtxt, "%lu", window);
    }
    printf("vcan_echo: %s txqueuelen=%ld window=%s frames=%lu sent=%lu received=%lu "
           "mismatches=%lu errframes=%lu enobufs_retries=%lu rx_dropped=%lu time=%.3fs: %s\n",
           iface, read_txqueuelen(iface), wtxt, n, st.sent, st.received, st.mismatches,
           st.errframes, st.enobufs, st.dropped, now_s() - t0, status == 0 ? "OK" : "FAIL");
    fflush(stdout);
    close(tx);
    close(rx);
    return status;
}

static int parse_ulong(const char *s, unsigned long *out)
{
    char *end;
    unsigned long v;
    errno = 0;
    v = strtoul(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v == 0u) {
        return -1;
    }
    *out = v;
    return 0;
}

int main(int argc, char **argv)
{
    unsigned long n = 0;
    unsigned long window = 64;
    int burst = 0;
    int i = 1;
    int status = 0;

    while (i < argc && argv[i][0] == '-') {
        if (strcmp(argv[i], "-b") == 0) {
            burst = 1;
            i++;
        } else if (strcmp(argv[i], "-w") == 0 && i + 1 < argc &&
                   parse_ulong(argv[i + 1], &window) == 0) {
            i += 2;
        } else {
            break;
        }
    }
    if (i >= argc || parse_ulong(argv[i], &n) != 0) {
        fprintf(stderr, "usage: vcan_echo [-b] [-w WINDOW] N [IFACE...]\n");
        return 2;
    }
    i++;
    if (burst) {
        window = ULONG_MAX;
    }
    if (i >= argc) {
        return echo_on("vcan0", n, window);
    }
    for (; i < argc; i++) {
        int r = echo_on(argv[i], n, window);
        if (r > status) {
            status = r;
        }
    }
    return status;
}
