#!/usr/bin/env python3
"""Each case at its truth: `stiction run model.toml` (the truth is the experiment's own
parameters) against the scipy-made measurement. RMS(stiction - data) / noise should be about 1:
two independent simulators agree to well below the noise, or the case is not a fair test.

Usage: python3 check_truth.py [--cases DIR] [--bin PATH]
"""
import argparse, csv, json, math, os, subprocess, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def column(path, name):
    with open(path) as fh:
        r = csv.reader(fh)
        head = [h.split(" [")[0] for h in next(r)]
        k = head.index(name)
        return [float(row[k]) for row in r]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default=os.path.join(HERE, "cases"))
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "stiction"))
    a = ap.parse_args()
    out = {}
    for d in sorted(x for x in os.listdir(a.cases) if x.startswith("case") and x[4:6].isdigit()):
        c = os.path.join(a.cases, d)
        info = json.load(open(os.path.join(c, "truth.json")))
        with tempfile.TemporaryDirectory() as tmp:
            p = subprocess.run([a.bin, "run", os.path.join(c, "model.toml"), "--out", tmp, "--no-plots", "--quiet",
                                "--set", "solver.rtol=1e-10", "--set", "solver.atol=1e-14"], capture_output=True, text=True)
            if p.returncode != 0:
                print(f"{d}: stiction failed: {p.stderr.strip()[-200:]}")
                continue
            x = column(os.path.join(tmp, info["name"] + ".csv"), "x")
        y = column(os.path.join(c, "data.csv"), "x")
        n = min(len(x), len(y))
        rms = math.sqrt(sum((x[i] - y[i]) ** 2 for i in range(n)) / n)
        out[d] = rms / info["noise_sigma"]
        print(f"{d}: RMS(stiction at the truth - data) = {rms:.3e} m = {out[d]:.3f} x the noise ({n} samples)")
    json.dump(out, open(os.path.join(a.cases, "truth_check.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
