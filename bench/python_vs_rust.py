#!/usr/bin/env python3
"""The Python module against the Rust library and the CLI, measured in one run.

1. Overhead per `stiction.run` call: the median of `stiction.run(text)` against the median of
   the same work in Rust (`Experiment::from_toml(text)?.run()`, the `run_timing` example), in
   interleaved rounds; also with a dict source and with `set=`.
2. A sweep of N points (default 10^6; `--points`): `stiction sweep` (CLI, writes the CSV and
   heat maps), `stiction.sweep` (a DataFrame), and `stiction.dask.sweep` on a 2-worker
   LocalCluster (one thread each, chunks of at most 50 000, at least 16): wall times, ratios, and a bit-for-bit
   check of the Dask table against the local one.

Run inside the environment `scripts/test-all.sh` makes (target/pyenv, with the module built):
    target/pyenv/bin/python bench/python_vs_rust.py [--points N] [--rounds R]
"""

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tomllib

import numpy as np
import pandas  # noqa: F401  (imported before timing, as in any session that uses the tables)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SMALL = os.path.join(ROOT, "bench", "python", "small_run.toml")

try:
    import stiction
    import stiction.dask
except ImportError:
    sys.exit("import stiction failed: run `bash scripts/test-all.sh` once (it builds the module "
             "into target/pyenv), then `target/pyenv/bin/python bench/python_vs_rust.py`")


def rust_median_us(path, repeats):
    out = subprocess.run(
        ["cargo", "run", "-q", "--release", "-p", "stiction", "--example", "run_timing", "--", path, str(repeats)],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    return float(out.split("median_us=")[1].split()[0])


def py_median_us(fn, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts) * 1e6


def overhead(path, rounds, repeats):
    text = open(path).read()
    doc = tomllib.loads(text)
    rows = {"rust": [], "py text": [], "py dict": [], "py text+set": []}
    for _ in range(rounds):
        rows["rust"].append(rust_median_us(path, repeats))
        rows["py text"].append(py_median_us(lambda: stiction.run(text), repeats))
        rows["py dict"].append(py_median_us(lambda: stiction.run(doc), repeats))
        rows["py text+set"].append(py_median_us(lambda: stiction.run(text, set={"plant.m": 2.0}), repeats))
    rust = statistics.median(rows["rust"])
    print(f"\n1. per-call overhead ({rounds} interleaved rounds x {repeats} calls, medians), "
          f"{os.path.basename(path)}: {len(stiction.run(text).t)} rows")
    print(f"   {'case':<14} {'median us':>10} {'- rust us':>10}")
    for k, v in rows.items():
        m = statistics.median(v)
        print(f"   {k:<14} {m:>10.1f} {m - rust:>10.1f}")
    print("   (`set=` re-checks the document once per changed path in Rust too: that part is the "
          "library's, not Python's)")


def study_text(n_side):
    return f"""
[study]
name = "python_bench_grid"
base = "{SMALL}"
metrics = ["final.x", "final.v"]
[set]
"experiment.t_end" = 0.01
[[axis]]
path = "plant.m"
from = 1.0
to = 3.0
n = {n_side}
[[axis]]
path = "initial.x"
from = 0.1
to = 2.0
n = {n_side}
"""


def sweeps(points):
    side = int(round(points ** 0.5))
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "grid.toml")
        open(path, "w").write(study_text(side))
        n = side * side
        exe = os.path.join(ROOT, "target", "release", "stiction")
        t0 = time.perf_counter()
        subprocess.run([exe, "sweep", path, "--out", os.path.join(d, "out"), "--quiet"], check=True)
        cli = time.perf_counter() - t0
        t0 = time.perf_counter()
        local = stiction.sweep(path)
        py = time.perf_counter() - t0
        from dask.distributed import Client, LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as lc, Client(lc) as c:
            # warm the workers (import, parse the study) on a few points each
            c.run(stiction.run_chunk, stiction.StudyRef.of(path), 0, 10, 1)
            chunk = max(1000, min(50_000, n // 16))  # 10^4-10^5 points a task, >= 16 tasks
            t0 = time.perf_counter()
            remote = stiction.dask.sweep(c, path, chunk_size=chunk)
            dk = time.perf_counter() - t0
        same = all(
            np.array_equal(local[k].to_numpy().view(np.int64), remote[k].to_numpy().view(np.int64))
            if local[k].dtype.kind == "f" else list(local[k]) == list(remote[k])
            for k in local.columns
        )
    print(f"\n2. sweep of {n} points (2 cores)")
    print(f"   stiction sweep (CLI, CSV + plots) {cli:8.2f} s")
    print(f"   stiction.sweep (DataFrame)        {py:8.2f} s   {py / cli:5.3f} x CLI")
    print(f"   stiction.dask.sweep (2 workers, chunks of {chunk}) {dk:8.2f} s   {dk / py:5.3f} x local   bit-identical: {same}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=2000)
    a = ap.parse_args()
    print(f"stiction {stiction.__version__}, Python {sys.version.split()[0]}, numpy {np.__version__}")
    overhead(SMALL, a.rounds, a.repeats)
    with tempfile.TemporaryDirectory() as d:
        tiny = os.path.join(d, "tiny_run.toml")  # 10 ms of the same run: 2 rows
        open(tiny, "w").write(open(SMALL).read().replace("t_end = 2.0", "t_end = 0.01"))
        overhead(tiny, a.rounds, a.repeats)
    sweeps(a.points)


if __name__ == "__main__":
    main()
