#!/usr/bin/python3
"""One link of tests/netns/bad_link_encounter.sh: prints the link's row of the table in
docs/deployment.md ("Two boxes under a bad network") and checks the report
(tests/support/split_report.py), that dsaa-report found no gap in any topic, that the link
carried frames both ways, delayed the UDP probe
by its delay each way and, on a lossy link, dropped frames both ways (netem's own counters with
the VM, the relay's with the emulator).
Usage: check_bad_link.py DIR NAME DELAY_MS LOSS_PCT. Exit 0 pass, 1 fail."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from split_report import split_checks  # noqa: E402

d, name, delay, loss = sys.argv[1:]
s = json.load(open(os.path.join(d, "report", "summary.json")))
e, l = s["eo"], s["eo_latency"]
kv = lambda f: dict(line.split() for line in open(os.path.join(d, f)) if line.strip())
st, kind = kv("link_stats.txt"), kv("link_kind.txt")["link"]
probe = open(os.path.join(d, "link_probe.txt")).read().split()
pr = dict(zip(probe[0::2], probe[1::2]))
h = lambda k: f"{l[k]['p50_ms']:.2f} / {l[k]['p99_ms']:.2f} / {l[k]['max_ms']:.2f}"
n = lambda k: int(st[k])
print(f"| {name} ({delay} ms, {loss} %), {kind} | {e['requests']:.0f} / {e['requests'] - e['unanswered']:.0f} | {e['correct']:.0f} | "
      f"{h('request_hop_at_eo_detection')} | {h('measurement_hop')} | {l['ip_rtt_messages_over_5ms']:.0f} of "
      f"{l['request_hop']['n'] + l['measurement_hop']['n']} | {st['dropped_a_to_b']} / {st['dropped_b_to_a']} of "
      f"{n('relayed_a_to_b') + n('dropped_a_to_b')} / {n('relayed_b_to_a') + n('dropped_b_to_a')} | "
      f"{h('request_to_measurement_received')} | {len(s['gaps'])} | {float(pr['rtt_p50_ms']):.2f} / {float(pr['rtt_p99_ms']):.2f} |")
checks = split_checks(s, float(delay))
checks.append((not s["gaps"], f"no topic silent for over 2 s (dsaa-report's gaps: {s['gaps']})"))
checks.append((n("relayed_a_to_b") > 0 and n("relayed_b_to_a") > 0,
               f"the link carried frames both ways ({st['relayed_a_to_b']} / {st['relayed_b_to_a']})"))
if float(delay) > 0:
    checks.append((float(pr["rtt_p50_ms"]) >= 2 * float(delay),
                   f"the link's round trip before the run: p50 {pr['rtt_p50_ms']} ms (>= twice the {delay} ms delay)"))
if float(loss) > 0:  # 1 % of tens of thousands of frames: none dropped one way is a broken link
    checks.append((n("dropped_a_to_b") > 0 and n("dropped_b_to_a") > 0,
                   f"the lossy link dropped frames both ways ({st['dropped_a_to_b']} / {st['dropped_b_to_a']})"))
bad = [what for ok, what in checks if not ok]
for what in bad:
    print(f"FAIL {name}: {what}", file=sys.stderr)
sys.exit(1 if bad else 0)
