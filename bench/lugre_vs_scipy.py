#!/usr/bin/env python3
"""LuGre stick-slip rig (Canudas de Wit et al. 1995, Figs. 5-6, Table I; 30 s): stiction
against scipy's solve_ivp in the same run.

Reference: scipy Radau at rtol 1e-10 (atol 1e-12). For each tolerance the script measures the
error of x(t) on a 0.1 s grid against the reference (max abs error / max |x|) and the median
wall time of several runs; it then prints our wall-time ratio against scipy at matched error
(scipy's time interpolated log-log at our error), and the issue's targets: for the error
bounds 1e-6 and 1e-8, the cheapest setting of each solver (over rtol and atol = rtol * 1e-2 or
rtol * 1e-4, the same scan for LSODA and for ours) whose error is within the bound, and LSODA's
time over ours (target >= 300x at 1e-6, >= 100x at 1e-8).

Usage: python3 bench/lugre_vs_scipy.py [--repeat N]
Installs numpy and scipy into bench/.venv if they are missing.
"""
import json, math, os, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


from peers import ensure_scipy  # noqa: E402

ensure_scipy()
import numpy as np  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

S0, S1, S2, FC, FS, VS = 1e5, math.sqrt(1e5), 0.4, 1.0, 1.5, 1e-3
M, K, VP, T_END = 1.0, 2.0, 0.1, 30.0
GRID = np.round(np.arange(0.0, T_END + 1e-9, 0.1), 10)


def rhs(t, s):
    x, v, z = s
    g = FC + (FS - FC) * math.exp(-(v / VS) ** 2)
    zd = v - S0 * abs(v) * z / g
    f = S0 * z + S1 * zd + S2 * v
    return [v, (K * (VP * t - x) - f) / M, zd]


def scipy_run(method, rtol, atol, repeat):
    walls = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T_END), [0.0, 0.0, 0.0], method=method, rtol=rtol, atol=atol, dense_output=True)
        walls.append(time.perf_counter() - t0)
    return float(np.median(walls)), sol.sol(GRID)[0], sol.status


def ours(rtol, repeat, method="ros34pw2", atol=None):
    """Our rig at `method` (a stepper name, `+predictive` for the predictive step-size
    controller instead of the integral one)."""
    exe = os.path.join(ROOT, "target", "release", "examples", "lugre_rig_timing")
    atol = rtol * 1e-2 if atol is None else atol
    stepper, _, control = method.partition("+")
    out = subprocess.check_output([exe, f"{rtol:e}", str(repeat), stepper, control or "integral", f"{atol:e}"],
                                  text=True)
    d = json.loads(out)
    t = np.array(d["t"])
    if len(t) != len(GRID) or np.max(np.abs(t - GRID)) > 1e-9:
        sys.exit("sample grids differ")
    return d["wall_median_s"], np.array(d["x"]), d


def err(x, ref):
    return float(np.max(np.abs(x - ref)) / np.max(np.abs(ref)))


def main():
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 5
    subprocess.check_call(["cargo", "build", "--release", "--quiet", "--example", "lugre_rig_timing"], cwd=ROOT)
    print("reference: scipy Radau rtol 1e-10 atol 1e-12 ...", flush=True)
    t_ref, ref, st = scipy_run("Radau", 1e-10, 1e-12, 1)
    print(f"  {t_ref:.2f} s, status {st}")
    _, x_tight, _ = ours(1e-12, 1)
    print(f"stiction at rtol 1e-12 vs reference: error {err(x_tight, ref):.2e}\n")

    # atol = rtol * 1e-2 for the curves; the error-bound summary also tries rtol * 1e-4 for
    # LSODA and ours (v ~ 1e-5 m/s and z ~ 1e-5 m while stuck, so atol sets the accuracy of
    # the creep before each break-away) and takes each solver's cheapest setting
    rows, extra, peers = [], [], {}
    print(f"{'solver':<22}{'rtol':>8}{'atol/rtol':>10}{'error':>12}{'median wall [s]':>18}")
    for method in ["Radau", "BDF", "LSODA"]:
        pts = []
        for af in [1e-2] + ([1e-4] if method == "LSODA" else []):
            tight = [3e-7, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9, 3e-10, 1e-10, 3e-11, 1e-11]
            for rtol in [1e-4, 1e-5, 1e-6] + (tight if method == "LSODA" else [1e-7, 1e-8]):
                w, x, st = scipy_run(method, rtol, rtol * af, max(1, repeat // 2))
                e = err(x, ref)
                (pts if af == 1e-2 else extra).append((e, w, rtol, af))
                print(f"{'scipy ' + method:<22}{rtol:>8.0e}{af:>10.0e}{e:>12.2e}{w:>18.4f}", flush=True)
        peers[method] = sorted(pts)
    # ours are sub-millisecond runs: many repeats for a stable median
    ours_repeat = max(repeat, 51)
    # the Rodas methods also with the predictive controller (Gustafsson): on this rig the
    # integral controller's steps grow too far into the creep before each break-away, whose
    # error the embedded estimates underrate (examples/rig_local_errors.rs), and the error is
    # then erratic in rtol; the predictive controller's is regular
    for ours_method in ["ros34pw2", "rodasp", "rodas5p", "rodasp+predictive", "rodas5p+predictive"]:
        for af in [1e-2, 1e-4]:
            for rtol in [1e-4, 1e-5, 1e-6, 5e-7, 2e-7, 1e-7, 5e-8, 2e-8, 1e-8, 5e-9, 2e-9, 1e-9, 1e-10]:
                w, x, d = ours(rtol, ours_repeat, ours_method, rtol * af)
                e = err(x, ref)
                (rows if af == 1e-2 else extra).append((ours_method, rtol, e, w, af))
                print(f"{'stiction ' + ours_method:<22}{rtol:>8.0e}{af:>10.0e}{e:>12.2e}{w:>18.6f}   "
                      f"steps {d['steps']} rejected {d['rejected']}", flush=True)
    lsoda_all = peers["LSODA"] + [p for p in extra if len(p) == 4]
    ours_all = rows + [p for p in extra if len(p) == 5]

    print("\nwall-time ratio scipy / stiction at matched error (log-log interpolation of scipy's curve):")
    for method, pts in peers.items():
        le = np.log([p[0] for p in pts])
        lw = np.log([p[1] for p in pts])
        order = np.argsort(le)
        le, lw = le[order], lw[order]
        for m, rtol, e, w, _ in rows:
            if le[0] <= math.log(e) <= le[-1]:
                ws = math.exp(np.interp(math.log(e), le, lw))
                print(f"  {m:<18} vs {method:<6} at error {e:.1e}: scipy {ws:.4f} s, stiction {w:.6f} s, ratio {ws / w:8.1f}x")
    print("\n(the scipy right-hand side is plain Python, as a user would write it)")
    threshold_summary(ours_all, sorted(lsoda_all), repeat)


def interleaved_ratio(lsoda_setting, ours_setting, rounds):
    """LSODA's time over ours for two chosen settings, timed in alternation (LSODA, ours,
    LSODA, ...) so that both see the same load: the median of the per-round ratios and their
    range. A round times LSODA as the median of 3 runs and ours as the median of 51."""
    (l_rtol, l_af), (m, rtol, af) = lsoda_setting, ours_setting
    ratios = []
    for _ in range(rounds):
        wl, _, _ = scipy_run("LSODA", l_rtol, l_rtol * l_af, 3)
        wo, _, _ = ours(rtol, 51, m, rtol * af)
        ratios.append(wl / wo)
    return float(np.median(ratios)), min(ratios), max(ratios)


def threshold_summary(rows, lsoda_pts, repeat):
    """The issue's targets: the cheapest setting of each solver whose error is at most 1e-6
    (1e-8), and scipy LSODA's time over ours (target >= 300x at 1e-6, >= 100x at 1e-8). The
    ratio is re-measured for the two chosen settings in interleaved rounds: the scan above
    times all of scipy's rows before ours, and a change of the machine's load between the
    two moves the ratio of the scan's times by more than the targets' margins."""
    print("\ncheapest run reaching each error bound (over every rtol and atol above):")
    for bound, target in [(1e-6, 300.0), (1e-8, 100.0)]:
        ours_best = {}
        for m, rtol, e, w, af in rows:
            if e <= bound and (m not in ours_best or w < ours_best[m][1]):
                ours_best[m] = (rtol, w, e, af)
        lsoda = [(w, e, lr, laf) for e, w, lr, laf in lsoda_pts if e <= bound]
        best = min(ours_best.items(), key=lambda kv: kv[1][1]) if ours_best else None
        for m, (rtol, w, e, af) in sorted(ours_best.items()):
            print(f"  <= {bound:.0e}: stiction {m:<18} rtol {rtol:.0e} atol {rtol * af:.0e}: {w * 1e3:.3f} ms (error {e:.1e})")
        if not lsoda:
            w_tight = min(lsoda_pts, key=lambda p: p[0])[:2]
            print(f"  <= {bound:.0e}: scipy LSODA reaches no error <= {bound:.0e} (its best {w_tight[0]:.1e} "
                  f"in {w_tight[1]:.4f} s): ratio at least {w_tight[1] / best[1][1]:.0f}x" if best else "")
            continue
        wl, el, lr, laf = min(lsoda)
        print(f"  <= {bound:.0e}: scipy LSODA rtol {lr:.0e} atol {lr * laf:.0e}: {wl * 1e3:.1f} ms (error {el:.1e})")
        if best:
            scan = wl / best[1][1]
            rounds = max(3, repeat)
            med, lo, hi = interleaved_ratio((lr, laf), (best[0], best[1][0], best[1][3]), rounds)
            verdict = "met" if med >= target else "not met"
            print(f"  <= {bound:.0e}: LSODA / stiction ({best[0]}) = {med:.0f}x, median of {rounds} interleaved "
                  f"rounds ({lo:.0f}-{hi:.0f}x; {scan:.0f}x from the scan's times) (target {target:.0f}x: {verdict})")


if __name__ == "__main__":
    main()
