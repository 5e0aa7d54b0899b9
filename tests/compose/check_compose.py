#!/usr/bin/python3
"""The compose simulation in podman containers, checked as the main job is checked
(ctest test_compose_encounter; scripts/compose.sh test; docs/deployment.md, "Containers").

Runs scripts/compose.sh up, checks while the encounter runs that every container is a network
host of its own on the internal bridge (its only interfaces lo and eth0, no route beyond the
bridge's subnet, the network internal, the host without an IPv4 address on it), waits (bounded)
for the scenario's container to end the run, stops everything (compose.sh down), runs
dsaa-report on the recording the RTT box's recorder wrote and checks the report: every EO
request answered, firm tracks, the alert raised, the IP <-> RTT hops within 5 ms. Exit 0 pass,
1 fail, 77 skip (podman cannot run containers here: the reason is printed).
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from split_report import split_checks  # noqa: E402

failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)
    return cond


def run(cmd, timeout, env=None):
    """Runs cmd (bounded); returns (exit code, output)."""
    try:
        p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout, env=env)
        return p.returncode, p.stdout
    except subprocess.TimeoutExpired as e:
        return None, (e.stdout or b"").decode() if isinstance(e.stdout, bytes) else (e.stdout or "")


def tail(path, n=25):
    try:
        with open(path, errors="replace") as f:
            return "".join(f.readlines()[-n:])
    except OSError as e:
        return f"({path}: {e})\n"


def isolation(project, env):
    net = f"{project}_dsaa"
    rc, out = run(["podman", "network", "inspect", net], 60, env)
    if not check(rc == 0, f"network {net} exists"):
        print(out)
        return
    info = json.loads(out)[0]
    check(info.get("internal") is True, f"network {net} is internal")
    subnet = info["subnets"][0]["subnet"]
    bridge = info.get("network_interface", "")
    rc, out = run(["ip", "-4", "addr", "show", "dev", bridge], 30)
    check(rc == 0 and "inet " not in out, f"the host has no IPv4 address on the bridge {bridge} (containers cannot reach it)")
    for box in ("sim", "ip", "rtt", "gcs"):
        c = f"{project}_{box}"
        rc, links = run(["podman", "exec", c, "/bin/ls", "/sys/class/net"], 60, env)
        check(rc == 0 and sorted(links.split()) == ["eth0", "lo"], f"{box}: its own network host, interfaces lo and eth0 ({links.split()})")
        rc, routes = run(["podman", "exec", c, "/bin/ip", "-4", "route"], 60, env)
        lines = [l for l in routes.splitlines() if l.strip()]
        net_part = subnet.split("/")[0].rsplit(".", 1)[0]
        check(rc == 0 and lines and all(l.startswith(net_part) for l in lines) and not any(l.startswith("default") for l in lines),
              f"{box}: routes only to the bridge's subnet {subnet} ({'; '.join(lines)})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--script", required=True)
    ap.add_argument("--build", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    env = dict(os.environ)
    project = env.get("DSAA_COMPOSE_PROJECT", "dsaa")
    t0 = time.monotonic()

    rc, out = run([a.script, "up"], 600, env)
    print(out, end="")
    if rc == 77:
        print("SKIPPED: podman cannot run containers here (see above)")
        return 77
    if rc != 0:
        run([a.script, "down"], 400, env)
        print(f"FAIL compose.sh up exited {rc}")
        return 1
    t_up = time.monotonic()
    try:
        isolation(project, env)
        wait_s = int(env.get("DSAA_COMPOSE_WAIT_S", "300"))
        rc, out = run([a.script, "wait"], wait_s + 30, env)
        print(out, end="")
        check(rc == 0, "the scenario's container ended the encounter (exit 0)")
    finally:
        t_end = time.monotonic()
        rc, out = run([a.script, "down"], 400, env)
        print(out, end="")
    t_down = time.monotonic()

    # Every box's launcher stopped clean (exit 0) and no service died.
    codes = {}
    try:
        with open(os.path.join(a.out, "exit_codes.txt")) as f:
            for line in f:
                k, v = line.split()
                codes[k] = v
    except OSError:
        pass
    for box in ("sim", "ip", "rtt", "gcs"):
        check(codes.get(box) == "0", f"{box}: container exited 0 (got {codes.get(box)})" + ("" if codes.get(box) == "0" else
              "\n" + tail(os.path.join(a.out, f"{box}.console.log"))))
    for box in ("sim", "ip", "rtt"):
        path = os.path.join(a.out, box, "health_summary.csv")
        try:
            with open(path) as f:
                rows = list(csv.DictReader(f))
        except OSError:
            rows = []
        check(rows, f"{box}: health summary written")
        for r in rows:
            check(r["last_state"] not in ("KILLED", "DIED") and r["restarts"] == "0",
                  f"{box}/{r['service']}: ran through (last state {r['last_state']}, restarts {r['restarts']})")

    rec = os.path.join(a.out, "recording.db")
    if not check(os.path.exists(rec), "the RTT box's recorder wrote the recording"):
        return 1
    rc, out = run([os.path.join(a.build, "bin", "dsaa-report"), "--recording", rec, "--out", os.path.join(a.out, "report")], 300)
    if not check(rc == 0 and os.path.exists(os.path.join(a.out, "report", "index.html")), "the report is written"):
        print(out)
        return 1
    with open(os.path.join(a.out, "report", "summary.json")) as f:
        s = json.load(f)
    eo = s["eo"]
    # The quasi-frontal flight test: the VLA tracked from ~5 km, EO requests at 5 Hz on the firm
    # track for most of the 80 s (the one-machine main job: ~300), every one answered; the IP <->
    # RTT hops across the container network within 5 ms.
    for ok, what in split_checks(s):
        check(ok, what)
    # The cameras see the intruder: correct detections, hardly a false one. How many depends on
    # the renderer's share of the CPU (main job, quiet machine: 128 correct of 238, the first at
    # 2.5 km; here 57 % at 2.4 km, and 31 % at 1.7 km with the machine loaded by other builds).
    check(eo["correct"] >= 20 and (eo["false_alarm_pct"] or 0) < 10,
          f"EO detections: {eo['correct']} correct (>= 20), {eo['false_alarm_pct']} % false (< 10), "
          f"{eo['missed']} missed, the first at {eo['first_detection_range_m']} m")
    fused = s["angle_errors_deg"]["fused"]["azimuth"]["n"]
    check(fused > 100 and s["tracks"]["unassociated_firm_samples"] == 0,
          f"firm tracks: {fused} firm-track samples, {s['tracks']['unassociated_firm_samples']} matching no intruder")
    levels = [e["level"] for e in s["alert_timeline"]]
    check(max(levels, default=0) >= 2, f"the alert raised (levels {levels})")
    print(f"timing: up {t_up - t0:.0f} s, encounter {t_end - t_up:.0f} s, down {t_down - t_end:.0f} s, total {time.monotonic() - t0:.0f} s")
    if failures:
        print(f"{len(failures)} check(s) failed; logs in {a.out}")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
