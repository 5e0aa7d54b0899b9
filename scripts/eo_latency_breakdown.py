#!/usr/bin/python3
"""Where a main run's EO request -> answer time goes, per answer status (docs/performance.md).

    /usr/bin/python3 scripts/eo_latency_breakdown.py out/main/recording.db [--slowest N]

Reads the recording (read-only) and decodes dsaa/eo/requests and dsaa/eo/measurements (XCDR1,
little endian, idl/Eo.idl). Per status, p50 / p99 / max in ms of:
  hop_in  request published (fusion) -> received by eo_detection (its DDS reception stamp)
  wait    received -> the answer's computation starts (the answer thread's queue)
  proc    the computation (processing_time_ns, stamped by eo_detection)
  pub     request published -> measurement published (eo_detection)
  rx      request published -> measurement received by the recorder (dsaa-report's figure)
and the median search-region area in px. dsaa-report's eo_latency is the reference for the
totals; this splits them."""
import math
import sqlite3
import struct
import sys

STATUS = ["DETECTED", "NO_DETECTION", "OUT_OF_FOV", "SUN_GLARE", "HORIZON_CLUTTER", "NO_FRESH_FRAME", "BAD_REQUEST"]


def pct(v, p):
    v = sorted(v)
    k = (len(v) - 1) * p
    f = math.floor(k)
    c = min(f + 1, len(v) - 1)
    return v[f] + (v[c] - v[f]) * (k - f)


class Cdr:
    def __init__(self, b):
        self.b, self.o = b, 4  # after the encapsulation header

    def get(self, fmt, n):
        self.o = 4 + ((self.o - 4 + n - 1) // n) * n
        v = struct.unpack_from("<" + fmt, self.b, self.o)[0]
        self.o += n
        return v

    def string(self):
        n = self.get("I", 4)
        v = self.b[self.o:self.o + n - 1].decode()
        self.o += n
        return v

    def header(self):
        return self.get("q", 8), self.get("q", 8), self.get("Q", 8), self.string()


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    slowest = int(sys.argv[sys.argv.index("--slowest") + 1]) if "--slowest" in sys.argv else 0
    db = sqlite3.connect("file:%s?mode=ro" % sys.argv[1], uri=True)
    topic = {n: i for i, n in db.execute("select id, name from topics")}
    published = {}
    for (p,) in db.execute("select payload from samples where topic_id=?", (topic["dsaa/eo/requests"],)):
        r = Cdr(p)
        h = r.header()
        published[r.get("Q", 8)] = (h[0], h[1])
    rows = []
    q = "select receive_time_ns, payload from samples where topic_id=?"
    for rt, p in db.execute(q, (topic["dsaa/eo/measurements"],)):
        r = Cdr(p)
        h = r.header()
        rid = r.get("Q", 8)
        r.get("I", 4)
        r.string()
        status = r.get("I", 4)
        r.get("I", 4)
        for _ in range(6):
            r.get("d", 8)
        ww, wh = [r.get("i", 4) for _ in range(4)][2:]
        r.get("d", 8), r.get("d", 8), r.get("I", 4), r.get("d", 8), r.get("I", 4), r.get("d", 8), r.get("q", 8)
        received, proc = r.get("q", 8), r.get("q", 8)
        if rid not in published:
            continue
        t, pub = published[rid]
        rows.append(dict(status=STATUS[status] if status < len(STATUS) else str(status), t_s=t / 1e9, area=ww * wh,
                         hop_in=(received - pub) / 1e6, wait=(h[1] - received - proc) / 1e6, proc=proc / 1e6,
                         pub=(h[1] - pub) / 1e6, rx=(rt - pub) / 1e6))

    def show(name, sel):
        if not sel:
            return
        cols = "  ".join("%s %.2f/%.2f/%.2f" % (k, pct([x[k] for x in sel], .5), pct([x[k] for x in sel], .99),
                                                 max(x[k] for x in sel)) for k in ("hop_in", "wait", "proc", "pub", "rx"))
        print("%-16s n=%-4d %s  area %d px" % (name, len(sel), cols, pct([x["area"] for x in sel], .5)))

    print("p50/p99/max [ms]")
    show("all", rows)
    for s in STATUS:
        show(s, [x for x in rows if x["status"] == s])
    for x in sorted(rows, key=lambda x: -x["rx"])[:slowest]:
        print("t %.2f s %s: proc %.2f, wait %.2f, hop_in %.2f, rx %.2f ms, area %d px" % (
            x["t_s"], x["status"], x["proc"], x["wait"], x["hop_in"], x["rx"], x["area"]))


main()
