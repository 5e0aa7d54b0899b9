#!/usr/bin/python3
"""Alert timeline plot of a dsaa-daa CSV (one intruder): alert level, separations with the
well-clear thresholds, and time to violation / TCPA.

usage: /usr/bin/python3 plot_alerts.py ALERTS.csv OUT.png [TITLE]
"""

from csvplot import FT, load, plt


def main():
    rows, out, title = load(__doc__)
    t0 = float(rows[0]["time_s"])
    t = [float(r["time_s"]) - t0 for r in rows]
    lvl = [int(r["alert_level"]) for r in rows]
    hsep = [float(r["hsep_m"]) for r in rows]
    vsep = [float(r["vsep_m"]) for r in rows]
    hmd = [float(r["hmd_m"]) for r in rows]
    ttv = [float(r["time_to_violation_s"]) if r["time_to_violation_s"] else float("nan") for r in rows]
    tcpa = [float(r["tcpa_s"]) for r in rows]

    fig, ax = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ax[0].step(t, lvl, where="post", color="k")
    colors = {1: "#f5d90a", 2: "#f59b0a", 3: "#e02020"}
    names = {1: "preventive", 2: "corrective", 3: "warning"}
    for i in range(len(t) - 1):
        if lvl[i] > 0:
            ax[0].axvspan(t[i], t[i + 1], color=colors[lvl[i]], alpha=0.35, lw=0)
    ax[0].set_yticks([0, 1, 2, 3])
    ax[0].set_yticklabels(["none", names[1], names[2], names[3]])
    ax[0].set_ylabel("alert level")
    ax[0].set_title(title + " — alerter " + rows[0]["alerter"])

    ax[1].semilogy(t, hsep, label="horizontal separation")
    ax[1].semilogy(t, hmd, "--", label="HMD (lookahead)")
    ax[1].semilogy(t, [max(v, 1.0) for v in vsep], label="vertical separation")
    ax[1].axhline(2200 * FT, color="C0", lw=0.8, ls=":", label="DMOD 2200 ft")
    ax[1].axhline(450 * FT, color="C2", lw=0.8, ls=":", label="ZTHR 450 ft")
    ax[1].axhline(500 * FT, color="r", lw=0.8, ls="-.", label="NMAC 500 ft")
    ax[1].set_ylabel("[m]")
    ax[1].legend(fontsize=7, loc="upper right")

    ax[2].plot(t, ttv, label="time to violation (warning volume)")
    ax[2].plot(t, tcpa, label="TCPA (horizontal)")
    ax[2].axhline(55, color="#f59b0a", lw=0.8, ls=":", label="corrective alerting time 55 s")
    ax[2].axhline(25, color="#e02020", lw=0.8, ls=":", label="warning alerting time 25 s")
    ax[2].set_ylim(0, 200)
    ax[2].set_ylabel("[s]")
    ax[2].set_xlabel("time from start of file [s]")
    ax[2].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    fig.savefig(out, dpi=90)


if __name__ == "__main__":
    main()
