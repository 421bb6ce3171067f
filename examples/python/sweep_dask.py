#!/usr/bin/env python3
"""A stick-slip map of the LuGre rig on a Dask cluster (here a 2-worker LocalCluster).

The shipped study studies/lugre_rig_k_vp.toml runs the rig from rest over the spring stiffness
k [N/m] and the pulling velocity vp [m/s] (log axes) and measures the steady stick-slip period
and the linear stability of steady sliding. stiction.dask.sweep sends one task per chunk of
points and gathers the same table stiction.sweep returns, bit for bit; the map is drawn from
that DataFrame: the period as colour (white: no steady cycle within the run), the points where
steady sliding is linearly unstable marked.

    python examples/python/sweep_dask.py [--out DIR] [--chunk-size N] [--workers 2]
"""

import argparse
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from dask.distributed import Client, LocalCluster  # noqa: E402

import stiction  # noqa: E402
import stiction.dask  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
STUDY = os.path.join(HERE, "..", "..", "studies", "lugre_rig_k_vp.toml")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="out/python")
    ap.add_argument("--chunk-size", type=int, default=10)
    ap.add_argument("--workers", type=int, default=2)
    a = ap.parse_args()

    with LocalCluster(n_workers=a.workers, threads_per_worker=1, dashboard_address=None) as lc, Client(lc) as client:
        df = stiction.dask.sweep(client, STUDY, chunk_size=a.chunk_size)
    failed = df[df["status"] != "success"]
    k = np.unique(df["plant.k"])
    vp = np.unique(df["plant.vp"])
    # grid order: the first axis (k) varies fastest
    period = df["analysis.period.period_s"].to_numpy().reshape(len(vp), len(k))
    unstable = df["analysis.sliding_stability.stable"].to_numpy().reshape(len(vp), len(k)) == 0

    fig, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    mesh = ax.pcolormesh(k, vp, np.ma.masked_invalid(period), shading="nearest", norm="log", cmap="viridis")
    fig.colorbar(mesh, ax=ax, label="stick-slip period [s]")
    kk, vv = np.meshgrid(k, vp)
    ax.scatter(kk[unstable], vv[unstable], marker="x", color="red", label="steady sliding linearly unstable")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("spring stiffness k [N/m]")
    ax.set_ylabel("pulling velocity $v_p$ [m/s]")
    ax.set_title("LuGre rig from rest (Table I): white = no steady cycle within 200 s")
    ax.legend(loc="upper right")
    os.makedirs(a.out, exist_ok=True)
    png = os.path.join(a.out, "lugre_rig_k_vp_dask.png")
    fig.savefig(png, dpi=120)
    cycles = np.isfinite(period).sum()
    print(f"{len(df)} points ({len(failed)} failed), {cycles} with a steady cycle, "
          f"{unstable.sum()} with unstable sliding; wrote {png}")


if __name__ == "__main__":
    main()
