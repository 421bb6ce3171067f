#!/usr/bin/env python3
"""The LuGre stick-slip rig (Canudas de Wit et al. 1995, Figs. 5-6) from Python.

A unit mass pulled through a spring (k = 2 N/m) whose end moves at vp = 0.1 m/s, with LuGre
friction of Table I: the spring force builds up while the mass sticks, the mass breaks away
near Fs = 1.5 N, slides, and sticks again. The run comes back as numpy arrays; the figure is
drawn here with matplotlib, on the paper's axes: positions [m] and velocity [m/s] (Fig. 5),
friction and spring force [N] (Fig. 6) over time [s].

    python examples/python/lugre_stick_slip.py [--out DIR] [--k 2.0]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import stiction  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
EXPERIMENT = os.path.join(HERE, "..", "..", "experiments", "lugre_stick_slip.toml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/python")
    ap.add_argument("--k", type=float, default=2.0, help="spring stiffness [N/m]")
    a = ap.parse_args()

    r = stiction.run(EXPERIMENT, set={"plant.k": a.k})
    if not r.success:
        raise SystemExit(f"the run ended with status {r.status}")
    period = r.analyses["period"]
    vp = r.params  # friction parameters, for the title
    # the rig's applied force is the spring's: f_applied = k (vp t - x)
    t, x, v = r.t, r["x"], r["v"]
    pull = 0.1 * t  # the spring's end [m]

    fig, ax = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True, constrained_layout=True)
    ax[0].plot(t, pull, "--", color="0.5", label="spring end $v_p t$")
    ax[0].plot(t, x, label="mass $x$")
    ax[0].set_ylabel("position [m]")
    ax[0].legend(loc="upper left")
    ax[1].plot(t, v)
    ax[1].set_ylabel("velocity [m/s]")
    ax[2].plot(t, r["friction"], label="friction $F$")
    ax[2].plot(t, r["f_applied"], "--", label="spring force $k(v_p t - x)$")
    ax[2].set_ylabel("force [N]")
    ax[2].set_xlabel("time [s]")
    ax[2].legend(loc="lower right")
    fc = vp["parameters"]["fc"]["value"]
    fs = vp["parameters"]["fs"]["value"]
    ax[0].set_title(
        f"LuGre stick-slip, k = {a.k:g} N/m, $F_c$ = {fc:g} N, $F_s$ = {fs:g} N\n"
        f"period {period['period_s']:.4g} s over {period['cycles']} steady cycles",
        fontsize=11,
    )
    for a_ in ax:
        a_.grid(alpha=0.3)
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "lugre_stick_slip_python.png")
    fig.savefig(png, dpi=120)
    print(f"period {period['period_s']:.6g} s ({period['cycles']} steady cycles); wrote {png}")


if __name__ == "__main__":
    main()
