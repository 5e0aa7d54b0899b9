#!/usr/bin/python3
"""Plots of a dsaa-report run: reads series.csv, latency.csv, alerts.csv from OUT and writes
range.png, azimuth.png, elevation.png, angle_errors.png, latency_hist.png, alerts.png.
Usage: /usr/bin/python3 plots.py OUT   (needs numpy and matplotlib)."""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v):
    try:
        return float(v)
    except (TypeError, ValueError):
        return float("nan")


STYLE = {
    "truth": dict(color="k", lw=1.2, label="truth"),
    "radar": dict(color="tab:blue", marker=".", ls="none", ms=5, label="radar (useful plots)"),
    "eo": dict(color="tab:green", marker="x", ls="none", ms=5, label="EO (correct)"),
    "eo_false": dict(color="tab:red", marker="x", ls="none", ms=5, label="EO (false alarm)"),
    "fused": dict(color="tab:orange", lw=1.0, label="fused (firm tracks)"),
}


def series_plots(out, rows):
    by = {}
    for r in rows:
        by.setdefault((r["source"], r["id"]), []).append((num(r["t_s"]), num(r["range_m"]), num(r["azimuth_deg"]), num(r["elevation_deg"])))
    for col, name, unit in ((1, "range", "m"), (2, "azimuth", "deg"), (3, "elevation", "deg")):
        fig, ax = plt.subplots(figsize=(10, 4))
        labelled = set()
        for (src, ident), pts in sorted(by.items()):
            if src not in STYLE:
                continue
            a = np.array(sorted(pts))
            if not np.isfinite(a[:, col]).any():
                continue
            st = dict(STYLE[src])
            if src in labelled:
                st.pop("label")
            elif src == "truth" or src == "fused":
                st["label"] = f"{st['label']}"
            labelled.add(src)
            ax.plot(a[:, 0], a[:, col], **st)
        ax.set_xlabel("time [s]")
        ax.set_ylabel(f"{name} [{unit}] (BRF)" if name != "range" else "range [m]")
        ax.set_title(f"{name} against time")
        ax.grid(True, alpha=0.3)
        if labelled:
            ax.legend(loc="best", fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(out, f"{name}.png"), dpi=90)
        plt.close(fig)


def error_plot(out, rows):
    truth = {}
    for r in rows:
        if r["source"] == "truth":
            truth.setdefault(r["id"], []).append((num(r["t_s"]), num(r["azimuth_deg"]), num(r["elevation_deg"])))
    fig, axs = plt.subplots(2, 1, figsize=(10, 5), sharex=True)
    for ident, pts in truth.items():
        a = np.array(sorted(pts))
        for src in ("radar", "eo", "fused"):
            m = np.array([(num(r["t_s"]), num(r["azimuth_deg"]), num(r["elevation_deg"])) for r in rows if r["source"] == src])
            if m.size == 0:
                continue
            taz = np.interp(m[:, 0], a[:, 0], a[:, 1])
            tel = np.interp(m[:, 0], a[:, 0], a[:, 2])
            st = dict(STYLE[src])
            st.pop("lw", None)
            st.update(marker=".", ls="none", ms=3)
            axs[0].plot(m[:, 0], (m[:, 1] - taz + 180) % 360 - 180, **st)
            st.pop("label", None)
            axs[1].plot(m[:, 0], m[:, 2] - tel, **st)
        break  # errors against the first intruder (the encounter's)
    axs[0].set_ylabel("azimuth error [deg]")
    axs[1].set_ylabel("elevation error [deg]")
    axs[1].set_xlabel("time [s]")
    for ax in axs:
        ax.grid(True, alpha=0.3)
    if axs[0].lines:
        axs[0].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "angle_errors.png"), dpi=90)
    plt.close(fig)


def latency_plot(out, rows):
    fig, ax = plt.subplots(figsize=(8, 4))
    for kind, color in (("request_to_received", "tab:blue"), ("request_hop", "tab:green"), ("measurement_hop", "tab:orange")):
        v = np.array([num(r["latency_ms"]) for r in rows if r["kind"] == kind])
        v = v[np.isfinite(v)]
        if v.size:
            ax.hist(v, bins=50, alpha=0.5, color=color, label=f"{kind} (n={v.size})")
    ax.axvline(5.0, color="r", ls="--", lw=1, label="5 ms (thesis table 2.3)")
    ax.set_xlabel("latency [ms]")
    ax.set_ylabel("count")
    ax.set_title("EO request / measurement latency")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "latency_hist.png"), dpi=90)
    plt.close(fig)


def alert_plot(out, rows):
    fig, ax = plt.subplots(figsize=(10, 2.5))
    if rows:
        t = [num(r["t_s"]) for r in rows]
        lv = [num(r["max_alert_level"]) for r in rows]
        ax.step(t, lv, where="post")
    ax.set_yticks([0, 1, 2, 3])
    ax.set_yticklabels(["none", "preventive", "corrective", "warning"])
    ax.set_xlabel("time [s]")
    ax.set_title("alert level")
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "alerts.png"), dpi=90)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plots.py OUT")
    out = sys.argv[1]
    rows = read(os.path.join(out, "series.csv"))
    series_plots(out, rows)
    error_plot(out, rows)
    latency_plot(out, read(os.path.join(out, "latency.csv")))
    alert_plot(out, read(os.path.join(out, "alerts.csv")))


if __name__ == "__main__":
    main()
