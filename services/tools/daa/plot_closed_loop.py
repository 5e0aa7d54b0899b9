#!/usr/bin/python3
"""Plan view and separations of a `dsaa-daa --closed-loop` trace.

usage: /usr/bin/python3 plot_closed_loop.py TRACE.csv OUT.png [TITLE]
"""
import math

from csvplot import FT, load, plt


def main():
    rows, out, title = load(__doc__)
    f = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    t0 = float(rows[0]["time_s"])
    t = [x - t0 for x in f("time_s")]
    on_n, on_e, on_d = f("own_n_m"), f("own_e_m"), f("own_d_m")
    off_n, off_e, off_d = f("off_own_n_m"), f("off_own_e_m"), f("off_own_d_m")
    in_n, in_e, in_d = f("intr1_n_m"), f("intr1_e_m"), f("intr1_d_m")
    active = [int(r["active"]) for r in rows]
    hs = lambda a, b, c, d: [math.hypot(a[i] - c[i], b[i] - d[i]) for i in range(len(a))]  # noqa: E731
    h_on, h_off = hs(on_n, on_e, in_n, in_e), hs(off_n, off_e, in_n, in_e)
    v_on = [abs(on_d[i] - in_d[i]) for i in range(len(t))]
    v_off = [abs(off_d[i] - in_d[i]) for i in range(len(t))]

    fig, ax = plt.subplots(1, 2, figsize=(12, 5))
    ax[0].plot(off_e, off_n, "k--", lw=1, label="own-ship, no avoidance")
    ax[0].plot(on_e, on_n, "C0", lw=1.5, label="own-ship, avoidance on")
    ae = [on_e[i] for i in range(len(t)) if active[i]]
    an = [on_n[i] for i in range(len(t)) if active[i]]
    ax[0].plot(ae, an, ".", color="C1", ms=2, label="escape commanded")
    ax[0].plot(in_e, in_n, "C3", lw=1.5, label="intruder")
    ax[0].plot(in_e[0], in_n[0], "C3o")
    ax[0].plot(on_e[0], on_n[0], "C0o")
    ax[0].set_aspect("equal", "datalim")
    ax[0].set_xlabel("east [m]")
    ax[0].set_ylabel("north [m]")
    ax[0].legend(fontsize=8)
    ax[0].set_title(title + " — plan view")
    ax[1].semilogy(t, h_off, "k--", lw=1, label="hsep, no avoidance")
    ax[1].semilogy(t, h_on, "C0", label="hsep, avoidance on")
    ax[1].semilogy(t, [max(v, 0.5) for v in v_off], "k:", lw=1, label="vsep, no avoidance")
    ax[1].semilogy(t, [max(v, 0.5) for v in v_on], "C2", label="vsep, avoidance on")
    ax[1].axhline(500 * FT, color="r", lw=0.8, ls="-.", label="NMAC 500 ft / 100 ft")
    ax[1].axhline(100 * FT, color="r", lw=0.8, ls="-.")
    ax[1].axhline(2200 * FT, color="C0", lw=0.8, ls=":", label="DMOD 2200 ft")
    ax[1].set_xlabel("time [s]")
    ax[1].set_ylabel("[m]")
    ax[1].legend(fontsize=7)
    ax[1].set_title("separations")
    fig.tight_layout()
    fig.savefig(out, dpi=85)


if __name__ == "__main__":
    main()
