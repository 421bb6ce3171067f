#!/usr/bin/env python3
"""Synthetic LuGre identification benchmark (issue: identification), stiction against scipy in
the same run.

The measurement: a unit mass without spring, m x'' = u(t) - F, u = 1.2 sin(0.5 t) + 0.3 sin(3.1 t)
N, LuGre Table I (sigma0 1e5, sigma1 sqrt(1e5), sigma2 0.4, Fc 1, Fs 1.5, vs 1e-3), states zero
at t = 0, 0-20 s at 1 kHz (20 001 samples), simulated by scipy Radau at rtol 1e-12 (not by
stiction), position plus Gaussian noise sigma = 1e-6 m (seed 1).

Fits all six parameters to x from two starts 30 % off, theta*(1.3, 0.7, 1.3, 0.7, 1.3, 0.7) and
theta*(0.7, 1.3, 0.7, 1.3, 0.7, 1.3):
  - stiction: `stiction fit bench/lugre_id/fit.toml` (simulation mode, bounded LM, log
    parameters, finite-difference Jacobian in parallel) -- wall time per start from its JSON;
  - scipy: least_squares (trf, log parameters, 2-point Jacobian) over solve_ivp (LSODA, rtol
    1e-8, atol 1e-12), same data, same starts.
Prints each parameter's relative error, the wall times and the ratios.

Usage: python3 bench/identify_lugre_vs_scipy.py [--scipy-max-nfev N] [--threads N] [--data-only]
Installs numpy and scipy into bench/.venv if they are missing.
"""
import json, math, os, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASE = os.path.join(HERE, "lugre_id")


from peers import ensure_scipy  # noqa: E402

ensure_scipy()
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402
from scipy.optimize import least_squares  # noqa: E402

TRUTH = np.array([1e5, math.sqrt(1e5), 0.4, 1.0, 1.5, 1e-3])
NAMES = ["sigma0", "sigma1", "sigma2", "fc", "fs", "vs"]
STARTS = {"start_a": TRUTH * [1.3, 0.7, 1.3, 0.7, 1.3, 0.7], "start_b": TRUTH * [0.7, 1.3, 0.7, 1.3, 0.7, 1.3]}
T = np.round(np.arange(0, 20001) * 1e-3, 10)


def u(t):
    return 1.2 * math.sin(0.5 * t) + 0.3 * math.sin(3.1 * t)


def rhs(theta):
    s0, s1, s2, fc, fs, vs = theta

    def f(t, y):
        x, v, z = y
        g = fc + (fs - fc) * math.exp(-((v / vs) ** 2))
        zd = v - s0 * abs(v) * z / g
        return [v, u(t) - (s0 * z + s1 * zd + s2 * v), zd]

    return f


def simulate(theta, method, rtol, atol):
    sol = solve_ivp(rhs(theta), (0, 20), [0, 0, 0], method=method, rtol=rtol, atol=atol, t_eval=T)
    if sol.status != 0 or sol.y.shape[1] != len(T):
        return None
    return sol.y[0]


def make_data():
    path = os.path.join(CASE, "data.csv")
    x = simulate(TRUTH, "Radau", 1e-12, 1e-14)
    rng = np.random.default_rng(1)
    y = x + 1e-6 * rng.standard_normal(len(T))
    with open(path, "w") as fh:
        fh.write("t,x\n")
        for t, v in zip(T, y):
            fh.write(f"{t:.3f},{v:.12e}\n")
    return y


def run_stiction(threads):
    exe = os.path.join(ROOT, "target", "release", "stiction")
    if not os.path.exists(exe):
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "stiction-cli"], cwd=ROOT)
    out = os.path.join(CASE, "out")
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    t0 = time.perf_counter()
    subprocess.check_call([exe, "fit", os.path.join(CASE, "fit.toml"), "--out", out, "--no-plots", "--quiet"], env=env)
    total = time.perf_counter() - t0
    rep = json.load(open(os.path.join(out, "lugre_id.fit.json")))
    res = {}
    for m in rep["models"]:
        p = np.array([q["value"] for q in m["parameters"]])
        res[m["label"]] = (p, m["optimiser"]["wall_s"], m["status"], m["optimiser"]["iterations"])
    return res, total


def run_scipy(y, max_nfev):
    res = {}
    for label, p0 in STARTS.items():
        def resid(q):
            x = simulate(np.exp(q), "LSODA", 1e-8, 1e-12)
            return (x - y) if x is not None else np.full(len(T), 1e3)
        t0 = time.perf_counter()
        r = least_squares(resid, np.log(p0), method="trf", max_nfev=max_nfev, x_scale="jac")
        res[label] = (np.exp(r.x), time.perf_counter() - t0, r.status, r.nfev)
    return res


def main():
    args = sys.argv[1:]
    max_nfev = int(args[args.index("--scipy-max-nfev") + 1]) if "--scipy-max-nfev" in args else 60
    threads = int(args[args.index("--threads") + 1]) if "--threads" in args else 1
    y = make_data()
    if "--data-only" in args:
        return
    ours, total = run_stiction(threads)
    print(f"stiction fit ({threads} thread(s)): {total:.2f} s for both starts")
    theirs = run_scipy(y, max_nfev)
    print(f"{'':10} {'':9}" + "".join(f"{n:>10}" for n in NAMES) + f"{'wall s':>9}")
    for label in STARTS:
        for who, (p, wall, status, it) in (("stiction", ours[label]), ("scipy", theirs[label])):
            err = np.abs(p / TRUTH - 1)
            print(f"{label:10} {who:9}" + "".join(f"{e:10.2e}" for e in err) + f"{wall:9.2f}  ({status}, {it})")
        ok = all(abs(ours[label][0][i] / TRUTH[i] - 1) < (0.05 if i == 1 else 0.01) for i in range(6))
        print(f"{label:10} target (1 %, sigma1 5 %, <= 5 s): {'met' if ok and ours[label][1] <= 5 else 'NOT met'};"
              f" time ratio scipy/stiction {theirs[label][1] / ours[label][1]:.1f}")


if __name__ == "__main__":
    main()
