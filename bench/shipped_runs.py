#!/usr/bin/env python3
"""End-to-end wall time of `stiction run` for every shipped experiment (whole process: parse,
simulate, analyses, CSV/JSON, figures), with the file's plots and with `--no-plots`.

Machines are shared and noisy: the experiments are run in interleaved rounds and the median
of the rounds is reported. Prints one row per experiment and how many are under 50 ms.

Usage: python3 bench/shipped_runs.py [--rounds N]
"""
import glob, os, statistics, subprocess, sys, tempfile, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    rounds = int(sys.argv[sys.argv.index("--rounds") + 1]) if "--rounds" in sys.argv else 3
    subprocess.check_call(["cargo", "build", "--release", "--quiet", "-p", "stiction-cli"], cwd=ROOT)
    exe = os.path.join(ROOT, "target", "release", "stiction")
    files = sorted(glob.glob(os.path.join(ROOT, "experiments", "*.toml")))
    times = {(f, mode): [] for f in files for mode in ("plots", "no-plots")}
    for _ in range(rounds):
        for f in files:
            for mode in ("plots", "no-plots"):
                out = tempfile.mkdtemp()
                args = [exe, "run", f, "--out", out, "--quiet"] + (["--no-plots"] if mode == "no-plots" else [])
                t0 = time.perf_counter()
                subprocess.run(args, check=True, stdout=subprocess.DEVNULL)
                times[(f, mode)].append(time.perf_counter() - t0)
    print(f"{'experiment':34} {'with plots [ms]':>16} {'--no-plots [ms]':>16}")
    under = {"plots": 0, "no-plots": 0}
    for f in files:
        row = []
        for mode in ("plots", "no-plots"):
            med = statistics.median(times[(f, mode)]) * 1e3
            under[mode] += med < 50.0
            row.append(med)
        print(f"{os.path.basename(f)[:-5]:34} {row[0]:16.1f} {row[1]:16.1f}")
    n = len(files)
    print(f"\nunder 50 ms: {under['plots']} of {n} with plots, {under['no-plots']} of {n} without "
          f"(medians of {rounds} interleaved rounds)")


if __name__ == "__main__":
    main()
