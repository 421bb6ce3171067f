#!/usr/bin/env python3
"""Run the identification suite: `stiction fit` on every case of make_cases.py, four starts
each, with the fit files as generated (defaults for every setting), and score each
(case, start):

  reached  -- the residual RMS is at most 1.5 x the true noise standard deviation (the global
              optimum: at the truth the RMS equals the noise);
  honest   -- a start that did not reach says so in its verdict (status lack_of_fit or
              not_converged), and one that reached is not called a lack of fit;
  errors   -- each parameter's relative error against the truth (Maxwell-slip elements
              matched by their slip displacement w/k, since their order is arbitrary).

Prints a Markdown table (one row per case and start) and the totals; writes
OUT/suite.json. Cases run two at a time, one thread each.

Usage: python3 run_suite.py [--cases DIR] [--out DIR] [--only N,...] [--jobs 2] [--bin PATH]
"""
import argparse, concurrent.futures as cf, json, math, os, shutil, subprocess, sys, time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
REACH = 1.5


def rel_errors(info, params):
    truth = info["truth"]
    fitted = [p["value"] for p in params]
    if info["law"] == "maxwell_slip":
        def elems(v):
            k, w = v[0:3], v[3:6]
            return sorted(zip([wi / ki for wi, ki in zip(w, k)], k, w))
        et, ef = elems(truth), elems(fitted)
        out = []
        for (_, kt, wt), (_, kf, wf) in zip(et, ef):
            out += [kf / kt - 1, wf / wt - 1]
        return out + [fitted[6] / truth[6] - 1]
    return [f / t - 1 for f, t in zip(fitted, truth)]


def run_case(case_dir, out, exe):
    info = json.load(open(os.path.join(case_dir, "truth.json")))
    o = os.path.join(out, info["name"])
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    t0 = time.time()
    p = subprocess.run([exe, "fit", os.path.join(case_dir, "fit.toml"), "--out", o, "--no-plots", "--quiet"],
                       capture_output=True, text=True, env=env)
    wall = time.time() - t0
    rows = []
    if p.returncode != 0:
        for j in range(len(info["starts"])):
            rows.append({"case": info["name"], "start": j, "error": p.stderr.strip()[-300:], "reached": False,
                         "honest": False, "status": "error", "wall_s": wall / 4})
        return info, rows
    rep = json.load(open(os.path.join(o, info["name"] + ".fit.json")))
    for j, m in enumerate(rep["models"]):
        ratio = m["fit"]["rms"] / info["noise_sigma"]
        reached = ratio <= REACH
        status = m["verdict"]["status"]
        # a miss must say so; a reached optimum must not be called a lack of fit
        honest = status != "lack_of_fit" if reached else status in ("lack_of_fit", "not_converged")
        d = m["verdict"]["diagnostics"]
        err = rel_errors(info, m["parameters"])
        # JSON writes an unbounded interval end as null
        lo_hi = [(-math.inf if p["ci95_hac"][0] is None else p["ci95_hac"][0],
                  math.inf if p["ci95_hac"][1] is None else p["ci95_hac"][1]) for p in m["parameters"]]
        inside = [lo <= t <= hi for (lo, hi), t in zip(lo_hi, info["truth"])]
        rows.append({
            "case": info["name"], "start": j, "ratio": ratio, "reached": reached, "status": status,
            "honest": honest, "max_err": max(abs(e) for e in err), "errors": err,
            "floor_ratio": d.get("residual_over_floor"), "tau": (d.get("whiteness") or {}).get("tau"),
            "covered": sum(inside), "k": len(inside), "iterations": m["optimiser"]["iterations"],
            "stop": m["optimiser"]["stop"], "failed": m["optimiser"]["failed_evaluations"],
            "wall_s": m["optimiser"]["wall_s"],
        })
    return info, rows


def fmt(x, spec=".3g"):
    return "—" if x is None else format(x, spec)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cases", default=os.path.join(HERE, "cases"))
    ap.add_argument("--out", default=os.path.join(HERE, "out"))
    ap.add_argument("--only", default="")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "stiction"))
    a = ap.parse_args()
    if not os.path.exists(a.bin):
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "stiction-cli"], cwd=ROOT)
    # a copy: a rebuild during the run must not change the binary under it
    os.makedirs(a.out, exist_ok=True)
    exe = os.path.join(a.out, "stiction-under-test")
    shutil.copy2(a.bin, exe)
    a.bin = exe
    only = {int(s) for s in a.only.split(",") if s}
    dirs = sorted(d for d in os.listdir(a.cases) if d.startswith("case") and d[4:6].isdigit() and (not only or int(d[4:6]) in only))
    t0 = time.time()
    results = []
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = [ex.submit(run_case, os.path.join(a.cases, d), a.out, a.bin) for d in dirs]
        for f in futs:
            info, rows = f.result()
            results.append((info, rows))
            for r in rows:
                print(f"{r['case']} start {r['start']}: {r['status']} "
                      f"{'reached' if r['reached'] else 'missed'} ratio {fmt(r.get('ratio'))} "
                      f"{'' if r['honest'] else '(verdict wrong) '}{r.get('error', '')}", file=sys.stderr, flush=True)
    total = time.time() - t0
    rows = [r for _, rs in results for r in rs]
    print("| case | law | plant | excitation | Hz | noise (rel, colour) | start | RMS / noise | reached | verdict | "
          "max param err | floor ratio | τ [samples] | truth in NW 95 % | iter | wall [s] |")
    print("|" + "---|" * 16)
    for info, rs in results:
        for r in rs:
            print(f"| {info['name'][:6]} | {info['law']} | {info['plant']} | {info['excitation']} | {info['rate_hz']} | "
                  f"{info['noise_rel']:.1e}{' c' if info['coloured'] else ''} | {r['start']} | {fmt(r.get('ratio'))} | "
                  f"{'yes' if r['reached'] else '**no**'} | {r['status']}{'' if r['honest'] else ' **(wrong)**'} | "
                  f"{fmt(r.get('max_err'), '.2g')} | {fmt(r.get('floor_ratio'), '.2f')} | {fmt(r.get('tau'), '.0f')} | "
                  f"{r.get('covered', '—')}/{r.get('k', '—')} | {r.get('iterations', '—')} | {fmt(r.get('wall_s'), '.1f')} |")
    n = len(rows)
    reached = sum(r["reached"] for r in rows)
    honest = sum(r["honest"] for r in rows)
    missed_said = sum((not r["reached"]) and r["honest"] for r in rows)
    false_alarm = sum(r["reached"] and r["status"] == "lack_of_fit" for r in rows)
    print(f"\nreached the optimum: {reached} of {n} ({100 * reached / max(n, 1):.0f} %); "
          f"misses that say so: {missed_said} of {n - reached}; reached but called a lack of fit: {false_alarm}; "
          f"verdict right: {honest} of {n}; wall {total:.0f} s with {a.jobs} jobs")
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, "suite.json"), "w") as fh:
        json.dump({"rows": rows, "wall_s": total, "reached": reached, "n": n, "honest": honest}, fh, indent=1)


if __name__ == "__main__":
    main()
