#!/usr/bin/python3
"""Round trips of UDP datagrams across the link between the two boxes' namespaces, before the
services start (docs/deployment.md, "Two boxes under a bad network"): that the link carries
traffic, and its own round-trip time (for the VM's bridge on a clean link: what the VM adds).

  udp_probe.py echo ADDR PORT              echoes every datagram back until SIGTERM
  udp_probe.py ping ADDR PORT [--count 200] [--interval-ms 10] [--wait-s 60]

ping first sends one probe every 0.2 s until one comes back (at most --wait-s: the link or the
echo not being up yet), then --count numbered probes --interval-ms apart, each waited for until
the next is due (0.5 s for the last), and prints "rtt_p50_ms X rtt_p99_ms Y rtt_max_ms Z lost N
of M". Exit 0 when the link answered, 1 when nothing came back within --wait-s.
"""
import argparse
import select
import signal
import socket
import struct
import sys
import time


def echo(addr, port):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind((addr, port))
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    while True:
        data, peer = s.recvfrom(2048)
        s.sendto(data, peer)


def ping(addr, port, count, interval, wait_s):
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.connect((addr, port))
    end = time.monotonic() + wait_s
    up = False
    while not up and time.monotonic() < end:
        s.send(struct.pack("!Id", 0xFFFFFFFF, 0.0))
        while select.select([s], [], [], 0.2)[0]:
            try:
                up = struct.unpack("!Id", s.recv(64))[0] == 0xFFFFFFFF or up
            except ConnectionRefusedError:  # the echo is not bound yet
                break
    if not up:
        print(f"udp_probe: no answer from {addr}:{port} within {wait_s:g} s", file=sys.stderr)
        return 1
    rtts = {}
    for seq in range(count):
        sent = time.monotonic()
        s.send(struct.pack("!Id", seq, sent))
        due = sent + (interval if seq + 1 < count else 0.5)
        while (left := due - time.monotonic()) > 0 and select.select([s], [], [], left)[0]:
            got, t = struct.unpack("!Id", s.recv(64))
            if got < count:
                rtts[got] = (time.monotonic() - t) * 1000
    r = sorted(rtts.values())
    pct = lambda p: r[min(len(r) - 1, int(p * len(r)))] if r else float("nan")
    print(f"rtt_p50_ms {pct(0.5):.3f} rtt_p99_ms {pct(0.99):.3f} rtt_max_ms {r[-1] if r else float('nan'):.3f} "
          f"lost {count - len(r)} of {count}")
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=["echo", "ping"])
    ap.add_argument("addr")
    ap.add_argument("port", type=int)
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--interval-ms", type=float, default=10)
    ap.add_argument("--wait-s", type=float, default=60)
    a = ap.parse_args()
    if a.mode == "echo":
        echo(a.addr, a.port)
    else:
        sys.exit(ping(a.addr, a.port, a.count, a.interval_ms / 1000, a.wait_s))


if __name__ == "__main__":
    main()
