"""Studies on a Dask cluster: one task per chunk of points, never one per point (Dask's
per-task overhead is 0.2-1 ms; a chunk of 10^4-10^5 points is 0.1-10 s of work).

>>> from dask.distributed import Client, LocalCluster
>>> client = Client(LocalCluster(n_workers=2, threads_per_worker=1))
>>> df = stiction.dask.sweep(client, "studies/lugre_rig_k_vp.toml", chunk_size=20_000)

The table equals ``stiction.sweep(study)`` bit for bit: each row depends on its point alone.
Workers need the study's base (and any data file it reads) at the same path, as on one
machine or a shared file system; the study text itself travels with the tasks.

Any engine that maps a function works the same way, e.g. Ray::

    import ray, stiction
    from stiction._study import StudyRef, chunks, run_chunk, assemble
    ref = StudyRef.of("studies/lugre_rig_k_vp.toml")
    task = ray.remote(run_chunk)
    parts = ray.get([task.remote(ref, s, e, 1) for s, e in chunks(ref.points, 20_000)])
    df = assemble(ref.columns(), parts)
"""

from __future__ import annotations

from typing import Any, Optional

from ._study import StudyRef, assemble, chunks, run_chunk

__all__ = ["sweep", "run_chunk"]


def sweep(client: Any, study: Any, chunk_size: int = 50_000, threads: Optional[int] = None, as_frame: Optional[bool] = None):
    """Run ``study`` on ``client`` (a ``dask.distributed.Client``) in chunks of
    ``chunk_size`` points and gather the table ``stiction.sweep`` returns.

    ``threads``: rayon threads inside each task; by default 1 when every worker thread runs
    a task (the workers' threads are the parallelism), else all cores of the worker."""
    ref = StudyRef.of(study)
    bounds = chunks(ref.points, chunk_size)
    if threads is None:
        info = client.scheduler_info()
        workers = info.get("workers", {}).values()
        per_worker = [w.get("nthreads", 1) for w in workers]
        threads = 1 if any(n > 1 for n in per_worker) or len(per_worker) > 1 else 0
    [ref_future] = client.scatter([ref], broadcast=True)
    futures = client.map(
        run_chunk,
        [ref_future] * len(bounds),
        [s for s, _ in bounds],
        [e for _, e in bounds],
        [threads] * len(bounds),
        pure=False,
    )
    parts = client.gather(futures)
    return assemble(ref.columns(), parts, as_frame)
