#!/usr/bin/python3
"""A bad Ethernet link in user space, the fallback of tests/netns/bad_link_encounter.sh where the
qemu VM with the kernel's netem (tests/netns/netem_vm.sh) cannot run (docs/deployment.md, "Two
boxes under a bad network").

  link_emulator.py --delay-ms 2 --loss-pct 1 [--seed 1] [--stats FILE]

Makes two TAP devices, dsaa_la and dsaa_lb, in the calling namespace (the caller moves them where
it wants them: the relay keeps their file descriptors), and relays every Ethernet frame between
them, each direction delayed by --delay-ms and each frame dropped with probability --loss-pct /
100 (netem's `delay 2ms loss 1%`). Runs SCHED_FIFO 50 when it can, so the delay is the link's,
not the scheduler's. Prints "ready" once both devices exist; on SIGTERM writes the counts (frames
relayed and dropped per direction, a_to_b being dsaa_la -> dsaa_lb, and the largest lateness of
a delayed frame) to --stats and removes the devices.
"""
import argparse
import fcntl
import heapq
import os
import random
import select
import signal
import struct
import sys
import time

TUNSETIFF = 0x400454CA
IFF_TAP = 0x0002
IFF_NO_PI = 0x1000


def tap(name):
    fd = os.open("/dev/net/tun", os.O_RDWR | os.O_NONBLOCK)
    fcntl.ioctl(fd, TUNSETIFF, struct.pack("16sH", name.encode(), IFF_TAP | IFF_NO_PI))
    return fd


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--delay-ms", type=float, default=2.0)
    ap.add_argument("--loss-pct", type=float, default=1.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--stats", default="")
    a = ap.parse_args()
    if not (0 <= a.delay_ms <= 1000 and 0 <= a.loss_pct <= 100):
        sys.exit("link_emulator: --delay-ms must be in [0, 1000] and --loss-pct in [0, 100]")
    rng = random.Random(a.seed)
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(50))
    except OSError as e:
        print(f"link_emulator: running without SCHED_FIFO ({e})", file=sys.stderr)
    fds = [tap("dsaa_la"), tap("dsaa_lb")]
    stop = []
    signal.signal(signal.SIGTERM, lambda *_: stop.append(1))
    signal.signal(signal.SIGINT, lambda *_: stop.append(1))
    print("ready", flush=True)
    delay = a.delay_ms / 1000.0
    queue = []  # (due, seq, out_fd, frame)
    seq = 0
    relayed = [0, 0]
    dropped = [0, 0]
    late_max = 0.0
    while not stop:
        timeout = max(0.0, queue[0][0] - time.monotonic()) if queue else 0.2
        try:
            ready, _, _ = select.select(fds, [], [], timeout)
        except InterruptedError:
            continue
        now = time.monotonic()
        for i, fd in enumerate(fds):
            if fd not in ready:
                continue
            while True:
                try:
                    frame = os.read(fd, 65536)
                except BlockingIOError:
                    break
                if rng.random() * 100 < a.loss_pct:
                    dropped[i] += 1
                    continue
                seq += 1
                heapq.heappush(queue, (now + delay, seq, fds[1 - i], frame, i))
        now = time.monotonic()
        while queue and queue[0][0] <= now:
            due, _, out, frame, i = heapq.heappop(queue)
            late_max = max(late_max, now - due)
            try:
                os.write(out, frame)
                relayed[i] += 1
            except OSError:
                dropped[i] += 1  # the device's queue was full: lost like on a congested link
    if a.stats:
        with open(a.stats, "w") as f:
            f.write(f"relayed_a_to_b {relayed[0]}\nrelayed_b_to_a {relayed[1]}\ndropped_a_to_b {dropped[0]}\n"
                    f"dropped_b_to_a {dropped[1]}\nlate_max_ms {late_max * 1000:.3f}\n")
    for fd in fds:
        os.close(fd)


if __name__ == "__main__":
    main()
