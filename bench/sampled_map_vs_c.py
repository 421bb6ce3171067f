#!/usr/bin/env python3
"""Exact sampled-data map with dry friction: stiction (Rust) against a plain C implementation
of the same map, compiled and run in the same run (gcc -O3; the drive's parameters are
run-time values in both, as when read from a file). Prints map steps per second per
core for both, their ratio, the checksums (they agree bit for bit: the same arithmetic, the
undamped parabola x + v t + a t²/2m in both), and stiction's speed-up over all cores (rayon).

Both programs are run in interleaved rounds (C, stiction, C, stiction, ...; each program
itself reports the median of its own five repetitions) and the medians over the rounds are
printed, with the range of the per-round ratios: on a shared machine one pair of runs can be
off by 1.5x either way.

Usage: python3 bench/sampled_map_vs_c.py [N_STEPS] [--rounds R]   (R default 5)
"""
import json, os, statistics, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    args = [a for a in sys.argv[1:]]
    rounds = 5
    if "--rounds" in args:
        k = args.index("--rounds")
        rounds = int(args[k + 1])
        del args[k:k + 2]
    n = args[0] if args else "20000000"
    starts = "64"
    exe = os.path.join(tempfile.mkdtemp(), "sampled_map_c")
    subprocess.check_call(["gcc", "-O3", "-o", exe, os.path.join(HERE, "sampled_map.c"), "-lm"])
    subprocess.check_call(["cargo", "build", "--release", "--quiet", "--example", "sampled_map_timing"], cwd=ROOT)
    for case in ["undamped", "mixed", "sliding"]:
        report(case, exe, n, starts, rounds)


def report(case, exe, n, starts, rounds):
    ours = os.path.join(ROOT, "target", "release", "examples", "sampled_map_timing")
    cs, rs = [], []
    for _ in range(rounds):
        cs.append(json.loads(subprocess.check_output([exe, n, starts, case], text=True)))
        rs.append(json.loads(subprocess.check_output([ours, n, starts, case], text=True)))
    ratios = sorted(c["steps_per_s"] / r["serial_steps_per_s"] for c, r in zip(cs, rs))
    med = lambda rows, key: statistics.median(x[key] for x in rows)
    c = dict(cs[0], steps_per_s=med(cs, "steps_per_s"))
    r = dict(rs[0], serial_steps_per_s=med(rs, "serial_steps_per_s"), parallel_steps_per_s=med(rs, "parallel_steps_per_s"))
    what = {
        "undamped": "m 1, c 0, kp 1, F 1e-3, ts 0.05: parabolic intervals (no exp/log), slides",
        "mixed": "c 0.1, F 0.05 N, settles into the dead zone (many stuck intervals)",
        "sliding": "c 0.1, F 1e-4 N, slides and reverses nearly every interval",
    }[case]
    print(f"\ncase {case}: {what}")
    print(f"map steps            : {r['steps']:.0f}")
    print(f"C (gcc -O3), 1 core  : {c['steps_per_s']:.3e} steps/s   checksum {c['checksum']:.15e}")
    print(f"stiction, 1 core     : {r['serial_steps_per_s']:.3e} steps/s   checksum {r['checksum']:.15e}")
    ns_r, ns_c = 1e9 / r['serial_steps_per_s'], 1e9 / c['steps_per_s']
    print(f"time per map step    : stiction {ns_r:.2f} ns, C {ns_c:.2f} ns (medians of {rounds} rounds): "
          f"stiction takes {ns_r / ns_c:.2f}x C's time (per-round ratios {ratios[0]:.2f}-{ratios[-1]:.2f})")
    print(f"stiction, {r['threads']} threads : {r['parallel_steps_per_s']:.3e} steps/s   speed-up {r['parallel_steps_per_s'] / r['serial_steps_per_s']:.2f}x")
    rel = abs(c['checksum'] - r['checksum']) / max(abs(c['checksum']), 1e-300)
    print(f"checksum agreement   : {rel:.1e} relative")


if __name__ == "__main__":
    main()
