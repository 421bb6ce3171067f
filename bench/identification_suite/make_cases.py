#!/usr/bin/env python3
"""The identification suite's cases, drawn from one seed fixed in advance (SEED), simulated by
scipy (models.py: the papers' equations, Radau / DOP853 at rtol 1e-12 with located switches),
independently of stiction.

Each case: a friction law (LuGre, elasto-plastic, Dahl, Maxwell-slip with 3 elements, Stribeck
with true stick), a plant (free mass, mass on a spring, the stick-slip rig, a mass under a
continuous PID loop), an excitation (multisine, chirp, ramps with dwell, reversals; for the rig
its pulling speed, for the loop a multisine reference or a step), a sampling rate (200 Hz to
5 kHz), position noise of 1e-7 to 1e-5 of the position range (white, or first-order filtered
on every third case), and four starts with every free parameter drawn log-uniformly within
+-60 % of the truth (x0.4 .. x1.6). The fit files carry the data, the model and the free list
only: nothing is tuned per case.

Writes DIR/<case>/{data.csv, input.csv, model.toml, fit.toml, truth.json} and DIR/cases.json.
Usage: python3 make_cases.py [--out DIR] [--only N,...] [--count N] [--small]
"""
import argparse, json, math, os, sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.dirname(HERE))
from peers import ensure_scipy  # noqa: E402

ensure_scipy()
import numpy as np  # noqa: E402

sys.path.insert(0, HERE)
from models import Plant, simulate  # noqa: E402

SEED = 20261225
COUNT = 24
LAWS = ["lugre", "dahl", "elasto_plastic", "maxwell_slip", "stribeck"]
PLANTS = ["mass", "spring", "rig", "pid"]
EXCITATIONS = ["multisine", "chirp", "ramps", "reversals"]
RATES = [200, 500, 1000, 2000, 5000]
MAX_SAMPLES = 12_000
SMALL_SAMPLES = 2_000  # --small: the reduced cases shipped for the test suite
START_SPREAD = 1.6  # starts in [truth / 2.5 ... ] no: [0.4, 1.6] x truth, log-uniform


def logu(rng, lo, hi):
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def draw_law(rng, law, m):
    if law in ("lugre", "elasto_plastic"):
        s0 = logu(rng, 1e4, 1e6)
        fc = logu(rng, 0.5, 3.0)
        p = {
            "sigma0": s0,
            "sigma1": logu(rng, 0.3, 1.5) * 2 * math.sqrt(s0 * m),
            "sigma2": logu(rng, 0.05, 1.0),
            "fc": fc,
            "fs": fc * logu(rng, 1.15, 1.8),
            "vs": logu(rng, 5e-4, 1e-2),
        }
        if law == "elasto_plastic":
            p["z_ba"] = logu(rng, 0.2, 0.7) * fc / s0
        return p
    if law == "dahl":
        return {"sigma": logu(rng, 1e4, 1e6), "fc": logu(rng, 0.5, 3.0), "i": logu(rng, 0.8, 1.6)}
    if law == "maxwell_slip":
        total = logu(rng, 0.5, 3.0)
        frac = rng.dirichlet([2.0, 2.0, 2.0])
        w = [float(total * f) for f in frac]
        # slip displacements w_i/k_i spread over 1e-6 .. 1e-4 m
        d = sorted(logu(rng, 1e-6, 1e-4) for _ in range(3))
        return {"k": [wi / di for wi, di in zip(w, d)], "w": w, "sigma2": logu(rng, 0.05, 1.0)}
    if law == "stribeck":
        fc = logu(rng, 0.5, 3.0)
        return {"fc": fc, "fs": fc * logu(rng, 1.15, 1.8), "vs": logu(rng, 5e-4, 1e-2), "sigma2": logu(rng, 0.05, 1.0)}
    raise ValueError(law)


def free_params(law, p):
    """Free paths and truth values (the fit's free list: every parameter of the law)."""
    if law == "maxwell_slip":
        names = [f"k{i + 1}" for i in range(3)] + [f"w{i + 1}" for i in range(3)] + ["sigma2"]
        vals = p["k"] + p["w"] + [p["sigma2"]]
    else:
        names, vals = list(p), list(p.values())
    return [f"friction.{n}" for n in names], vals


def friction_table(law, p):
    if law == "maxwell_slip":
        return {"model": law, "elements": 3, **{f"k{i + 1}": p["k"][i] for i in range(3)},
                **{f"w{i + 1}": p["w"][i] for i in range(3)}, "sigma2": p["sigma2"]}
    if law == "stribeck":
        return {"model": law, "delta": 2.0, **p}
    return {"model": law, **p}


def pwl_fn(knots):
    kt, ku = np.array([k[0] for k in knots]), np.array([k[1] for k in knots])
    return lambda t: float(np.interp(t, kt, ku))


def draw_case(rng, i, max_samples=MAX_SAMPLES):
    law = LAWS[i % len(LAWS)]
    kind = PLANTS[i % len(PLANTS)]
    exc = EXCITATIONS[(i // len(PLANTS)) % len(EXCITATIONS)]
    rate = RATES[int(rng.integers(len(RATES)))]
    T = min(logu(rng, 8.0, 20.0), max_samples / rate)
    T = math.floor(T * 10) / 10
    m = logu(rng, 0.5, 3.0)
    p = draw_law(rng, law, m)
    level = p.get("fs", p.get("fc", sum(p.get("w", [0]))))
    plant = {"type": "mass", "m": m}
    inp, ref, pid, knots = None, None, None, None
    k = 0.0
    if kind == "spring":
        k = logu(rng, 5.0, 50.0)
        plant["k"] = k
    if kind in ("mass", "spring"):
        amp = level * logu(rng, 1.3, 2.5)
        if exc == "multisine":
            n = 3
            om = sorted(logu(rng, 0.4, 6.0) for _ in range(n))
            a = [amp * w for w in rng.dirichlet([3.0] * n)]
            inp = {"type": "multisine", "amplitudes": a, "omegas": om}
            u = lambda t: sum(ai * math.sin(wi * t) for ai, wi in zip(a, om))  # noqa: E731
        else:
            if exc == "chirp":
                f0, f1 = logu(rng, 0.05, 0.2), logu(rng, 0.5, 2.0)
                tk = np.arange(0.0, T + 1e-9, 0.01)
                uk = amp * np.sin(2 * math.pi * (f0 * tk + (f1 - f0) * tk**2 / (2 * T)))
                knots = list(zip(tk.tolist(), uk.tolist()))
            elif exc == "ramps":
                n = 4
                seg = T / (2 * n)
                knots, t0 = [(0.0, 0.0)], 0.0
                for j in range(n):
                    lvl = amp * (1 if j % 2 == 0 else -1) * logu(rng, 0.7, 1.0)
                    knots += [(t0 + seg, lvl), (t0 + 2 * seg, lvl)]
                    t0 += 2 * seg
            else:  # reversals: a triangle wave of the force
                n = int(rng.integers(4, 8))
                knots = [(0.0, 0.0)] + [((j + 0.5) * T / n, amp * (1 if j % 2 == 0 else -1)) for j in range(n)]
                knots.append((T, 0.0))
            u = pwl_fn(knots)
            inp = {"type": "data", "file": "input.csv", "column": "u"}
        pl = Plant(kind, m, k=k, u=u)
    elif kind == "rig":
        k = logu(rng, 1.0, 10.0)
        # the spring force reaches the break-away level within the first fifth of the run
        vp = level * logu(rng, 1.0, 2.0) / (k * T / 5)
        plant = {"type": "stick_slip_rig", "m": m, "k": k, "vp": vp}
        pl = Plant("rig", m, k=k, vp=vp)
    else:
        # the loop's force on an error of the reference's size is 2-5 times the friction level
        if exc in ("multisine", "chirp"):
            a = [logu(rng, 0.005, 0.05), logu(rng, 0.002, 0.02)]
            om = [logu(rng, 0.3, 1.0), logu(rng, 1.0, 4.0)]
            ref = {"type": "multisine", "amplitudes": a, "omegas": om}
            r = lambda t: (sum(ai * math.sin(wi * t) for ai, wi in zip(a, om)),  # noqa: E731
                           sum(ai * wi * math.cos(wi * t) for ai, wi in zip(a, om)))
            size = sum(a)
        else:
            r0 = logu(rng, 0.01, 0.2)
            ref = {"type": "constant", "value": r0}
            r = lambda t: (r0, 0.0)  # noqa: E731
            size = r0
        kp = level * logu(rng, 2.0, 5.0) / size
        kd = 2 * logu(rng, 0.4, 1.0) * math.sqrt(kp * m)
        ki = kp * logu(rng, 0.3, 1.5)
        pid = [kp, ki, kd]
        pl = Plant("pid", m, pid=pid, r=r)
    dt = 1.0 / rate
    t = np.round(np.arange(0, int(round(T * rate)) + 1) * dt, 10)
    return {
        "law": law, "plant_kind": kind, "excitation": exc if kind not in ("rig",) else "pulled spring",
        "rate_hz": rate, "t_end": float(t[-1]), "m": m, "truth": p, "plant": plant, "input": inp,
        "reference": ref, "pid": pid, "knots": knots, "sim": (pl, law, p), "t": t,
    }


def noise(rng, n, sigma, coloured):
    e = rng.standard_normal(n)
    if coloured:
        a = 0.9
        f = np.empty(n)
        f[0] = e[0]
        for j in range(1, n):
            f[j] = a * f[j - 1] + math.sqrt(1 - a * a) * e[j]
        e = f
    return sigma * e


def toml_value(v):
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    return repr(float(v)) if not isinstance(v, int) else str(v)


def inline(d):
    return "{ " + ", ".join(f"{json.dumps(k) if '.' in k else k} = {toml_value(v)}" for k, v in d.items()) + " }"


def write_case(root, name, c, starts, paths):
    d = os.path.join(root, name)
    os.makedirs(d, exist_ok=True)
    lines = [f"# identification suite case {name} (make_cases.py, seed {SEED}): {c['law']} on {c['plant_kind']}, "
             f"{c['excitation']}", "", "[experiment]", f'name = "{name}"', f"t_end = {c['t_end']!r}", "", "[plant]"]
    lines += [f"{k} = {toml_value(v)}" for k, v in c["plant"].items()]
    lines += ["", "[friction]"] + [f"{k} = {toml_value(v)}" for k, v in friction_table(c["law"], c["truth"]).items()]
    if c["input"]:
        lines += ["", "[input]"] + [f"{k} = {toml_value(v)}" for k, v in c["input"].items()]
    if c["pid"]:
        kp, ki, kd = c["pid"]
        lines += ["", "[controller]", 'type = "pid"', f"kp = {kp!r}", f"ki = {ki!r}", f"kd = {kd!r}"]
        lines += ["", "[reference]"] + [f"{k} = {toml_value(v)}" for k, v in c["reference"].items()]
    lines += ["", "[output]", f"interval = {1.0 / c['rate_hz']!r}", "plots = []", ""]
    with open(os.path.join(d, "model.toml"), "w") as fh:
        fh.write("\n".join(lines))
    if c["knots"]:
        with open(os.path.join(d, "input.csv"), "w") as fh:
            fh.write("t,u\n" + "".join(f"{t!r},{u!r}\n" for t, u in c["knots"]))
    fit = ["# the suite's fit: the data, the model, the free list; every setting a default", "[fit]",
           f'name = "{name}"', 'mode = "simulation"', 'experiment = "model.toml"', "", "[data]",
           'file = "data.csv"', 'columns = { t = "t", x = "x" }', f"fit = [0.0, {c['t_end']!r}]", ""]
    for j, s in enumerate(starts):
        fit += ["[[model]]", f'label = "start_{j}"', "free = " + toml_value(paths),
                "start = " + inline(dict(zip(paths, s))), ""]
    with open(os.path.join(d, "fit.toml"), "w") as fh:
        fh.write("\n".join(fit))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default=os.path.join(HERE, "cases"))
    ap.add_argument("--only", default="")
    ap.add_argument("--count", type=int, default=COUNT)
    ap.add_argument("--small", action="store_true", help=f"at most {SMALL_SAMPLES} samples a case")
    a = ap.parse_args()
    only = {int(s) for s in a.only.split(",") if s}
    rng = np.random.default_rng(SEED)
    index = []
    for i in range(a.count):
        # every case's draws come from its own stream: --only N gives the same case N
        crng = np.random.default_rng([SEED, i])
        c = draw_case(crng, i, SMALL_SAMPLES if a.small else MAX_SAMPLES)
        paths, truth = free_params(c["law"], c["truth"])
        starts = [[v * logu(crng, 0.4, 1.6) for v in truth] for _ in range(4)]
        sigma_rel = logu(crng, 1e-7, 1e-5)
        coloured = i % 3 == 2
        name = f"case{i:02d}_{c['law']}_{c['plant_kind']}"
        if only and i not in only:
            continue
        x = simulate(c["sim"], c["t"])
        if not np.all(np.isfinite(x)):
            raise RuntimeError(f"{name}: the reference simulation has gaps")
        span = float(x.max() - x.min())
        sigma = sigma_rel * span
        y = x + noise(crng, len(x), sigma, coloured)
        write_case(a.out, name, c, starts, paths)
        d = os.path.join(a.out, name)
        with open(os.path.join(d, "data.csv"), "w") as fh:
            fh.write("t,x\n" + "".join(f"{float(t)!r},{float(v)!r}\n" for t, v in zip(c["t"], y)))
        info = {"name": name, "law": c["law"], "plant": c["plant_kind"], "excitation": c["excitation"],
                "rate_hz": c["rate_hz"], "t_end": c["t_end"], "samples": len(x), "noise_sigma": sigma,
                "noise_rel": sigma_rel, "coloured": coloured, "free": paths, "truth": truth, "starts": starts,
                "clean_rms_of_noise": float(np.sqrt(np.mean((y - x) ** 2)))}
        with open(os.path.join(d, "truth.json"), "w") as fh:
            json.dump(info, fh, indent=1)
        index.append(info)
        print(f"{name}: {len(x)} samples at {c['rate_hz']} Hz, range {span:.3g} m, noise {sigma:.2e} m"
              f"{' (coloured)' if coloured else ''}", flush=True)
    if not only:
        with open(os.path.join(a.out, "cases.json"), "w") as fh:
            json.dump(index, fh, indent=1)


if __name__ == "__main__":
    main()
