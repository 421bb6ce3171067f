#!/usr/bin/env python3
"""Exact sampled-data map with dry friction: stiction (Rust) against a plain C implementation
of the same map, compiled and run in the same run (gcc -O3; the drive's parameters are
run-time values in both, as when read from a file). Prints map steps per second per
core for both, their ratio, the checksums (they agree bit for bit: the same arithmetic, the
undamped parabola x + v t + a t²/2m in both), and stiction's speed-up over all cores (rayon).

Usage: python3 bench/sampled_map_vs_c.py [N_STEPS]
"""
import json, os, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def main():
    n = sys.argv[1] if len(sys.argv) > 1 else "20000000"
    starts = "64"
    exe = os.path.join(tempfile.mkdtemp(), "sampled_map_c")
    subprocess.check_call(["gcc", "-O3", "-o", exe, os.path.join(HERE, "sampled_map.c"), "-lm"])
    subprocess.check_call(["cargo", "build", "--release", "--quiet", "--example", "sampled_map_timing"], cwd=ROOT)
    for case in ["undamped", "mixed", "sliding"]:
        report(case, exe, n, starts)


def report(case, exe, n, starts):
    c = json.loads(subprocess.check_output([exe, n, starts, case], text=True))
    r = json.loads(subprocess.check_output([os.path.join(ROOT, "target", "release", "examples", "sampled_map_timing"), n, starts, case], text=True))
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
    print(f"time per map step    : stiction {ns_r:.2f} ns, C {ns_c:.2f} ns: stiction takes {ns_r / ns_c:.2f}x C's time")
    print(f"stiction, {r['threads']} threads : {r['parallel_steps_per_s']:.3e} steps/s   speed-up {r['parallel_steps_per_s'] / r['serial_steps_per_s']:.2f}x")
    rel = abs(c['checksum'] - r['checksum']) / max(abs(c['checksum']), 1e-300)
    print(f"checksum agreement   : {rel:.1e} relative")


if __name__ == "__main__":
    main()
