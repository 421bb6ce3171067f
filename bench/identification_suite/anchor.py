#!/usr/bin/env python3
"""The scipy anchor on the suite's cases: what a user gets from scipy.optimize.least_squares
(trf, log parameters, 2-point Jacobian, the library's defaults otherwise) over solve_ivp, on
the same data and from the same starts as `stiction fit`. The simulations are models.py's
(the suite's own reference, but LSODA at rtol 1e-8 here so that a fit ends in reasonable time), each
start under a wall-time budget (--budget, default 120 s; a start that runs out reports the
best point it had). Smooth laws only (LuGre, Dahl, elasto-plastic): the hybrid laws' event
loop in Python is too slow for hundreds of evaluations.

Usage: python3 anchor.py [--cases DIR] [--only N,...] [--starts 0,1] [--budget S]
Prints one line per (case, start) and writes DIR/anchor.json.
"""
import argparse, json, math, os, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from peers import ensure_scipy  # noqa: E402

ensure_scipy()
import numpy as np  # noqa: E402
from scipy.optimize import least_squares  # noqa: E402

sys.path.insert(0, HERE)
import make_cases as mc  # noqa: E402
import models  # noqa: E402

SMOOTH = ("lugre", "dahl", "elasto_plastic")


class OutOfTime(Exception):
    pass


def anchor(i, start, budget):
    crng = np.random.default_rng([mc.SEED, i])
    c = mc.draw_case(crng, i)
    paths, truth = mc.free_params(c["law"], c["truth"])
    name = f"case{i:02d}_{c['law']}_{c['plant_kind']}"
    d = os.path.join(HERE, "cases", name)
    info = json.load(open(os.path.join(d, "truth.json")))
    y = np.loadtxt(os.path.join(d, "data.csv"), delimiter=",", skiprows=1)[:, 1]
    p0 = np.array(info["starts"][start])
    names = [p.split(".", 1)[1] for p in paths]
    plant, law, _ = c["sim"]
    t = c["t"]
    t0 = time.time()
    best = {"cost": math.inf, "p": p0}
    # the deadline is checked inside every right-hand side: one simulation at a start can take
    # minutes (Dahl with i < 1 is non-Lipschitz)
    applied = plant.applied

    def timed(*args):
        if time.time() - t0 > budget:
            raise OutOfTime
        return applied(*args)

    plant.applied = timed
    models.RTOL, models.ATOL, models.METHOD = 1e-8, 1e-12, "LSODA"

    def resid(lq):
        if time.time() - t0 > budget:
            raise OutOfTime
        p = dict(zip(names, np.exp(lq)))
        try:
            x = models.simulate_smooth(plant, law, p, t)
            r = x - y
            if not np.all(np.isfinite(r)):
                raise RuntimeError
        except OutOfTime:
            raise
        except Exception:
            r = np.full(len(y), 1e3)
        cst = float(r @ r)
        if cst < best["cost"]:
            best.update(cost=cst, p=np.exp(lq))
        return r

    status = "converged"
    try:
        least_squares(resid, np.log(p0), method="trf", x_scale="jac")
    except OutOfTime:
        status = f"out of time ({budget:.0f} s)"
    rms = math.sqrt(best["cost"] / len(y))
    ratio = rms / info["noise_sigma"]
    return {"case": name, "start": start, "ratio": ratio, "reached": ratio <= 1.5, "status": status,
            "max_err": float(max(abs(a / b - 1) for a, b in zip(best["p"], truth))), "wall_s": time.time() - t0}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", default="")
    ap.add_argument("--starts", default="0")
    ap.add_argument("--budget", type=float, default=120.0)
    a = ap.parse_args()
    only = [int(s) for s in a.only.split(",") if s] or [i for i in range(mc.COUNT) if mc.LAWS[i % 5] in SMOOTH]
    rows = []
    for i in only:
        if mc.LAWS[i % len(mc.LAWS)] not in SMOOTH:
            continue
        for s in (int(x) for x in a.starts.split(",")):
            r = anchor(i, s, a.budget)
            rows.append(r)
            print(f"{r['case']} start {s}: scipy RMS / noise {r['ratio']:.3g} "
                  f"({'reached' if r['reached'] else 'missed'}), max param err {r['max_err']:.2g}, "
                  f"{r['status']}, {r['wall_s']:.0f} s", flush=True)
    with open(os.path.join(HERE, "cases", "anchor.json"), "w") as fh:
        json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main()
