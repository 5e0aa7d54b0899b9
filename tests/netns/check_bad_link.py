#!/usr/bin/python3
"""One link of tests/netns/bad_link_encounter.sh: prints the link's row of the table in
docs/deployment.md ("A bad link between the boxes") and checks the report
(tests/support/split_report.py) and that the emulator dropped frames on a lossy link.
Usage: check_bad_link.py DIR NAME DELAY_MS LOSS_PCT. Exit 0 pass, 1 fail."""
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from split_report import split_checks  # noqa: E402

d, name, delay, loss = sys.argv[1:]
s = json.load(open(os.path.join(d, "report", "summary.json")))
e, l = s["eo"], s["eo_latency"]
st = dict(line.split() for line in open(os.path.join(d, "link_stats.txt")))
h = lambda k: f"{l[k]['p50_ms']:.2f} / {l[k]['p99_ms']:.2f} / {l[k]['max_ms']:.2f}"
print(f"| {name} ({delay} ms, {loss} %) | {e['requests']:.0f} / {e['requests'] - e['unanswered']:.0f} | {e['correct']:.0f} | "
      f"{h('request_hop_at_eo_detection')} | {h('measurement_hop')} | {l['ip_rtt_messages_over_5ms']:.0f} of "
      f"{l['request_hop']['n'] + l['measurement_hop']['n']} | {st['dropped_a_to_b']} / {st['dropped_b_to_a']} of "
      f"{int(st['relayed_a_to_b']) + int(st['dropped_a_to_b'])} / {int(st['relayed_b_to_a']) + int(st['dropped_b_to_a'])} |")
checks = split_checks(s, float(delay))
if float(loss) > 0:
    dropped = int(st["dropped_a_to_b"]) + int(st["dropped_b_to_a"])
    checks.append((dropped > 0, f"the lossy link dropped frames ({dropped})"))
bad = [what for ok, what in checks if not ok]
for what in bad:
    print(f"FAIL {name}: {what}", file=sys.stderr)
sys.exit(1 if bad else 0)
