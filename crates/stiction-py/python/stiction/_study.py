"""Studies from Python: the local sweep and ``run_chunk``, the plain function a distributed
engine (Dask, Ray, joblib, ``concurrent.futures``) maps over chunks of points."""

from __future__ import annotations

import hashlib
import threading
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

from . import _stiction
from ._source import read_with_dir


@dataclass(frozen=True)
class StudyRef:
    """A study as text and the folder its base is relative to: small and picklable, so it
    travels to workers, which parse it once (cached by content)."""

    text: str
    dir: str

    @classmethod
    def of(cls, study: Any) -> "StudyRef":
        if isinstance(study, StudyRef):
            return study
        text, folder = read_with_dir(study)
        return cls(text, folder)

    @property
    def key(self) -> str:
        return hashlib.sha256((self.dir + "\0" + self.text).encode()).hexdigest()

    def handle(self) -> Any:
        """The parsed study, parsed once per process."""
        key = self.key
        with _LOCK:
            h = _HANDLES.get(key)
        if h is None:
            h = _stiction.StudyHandle(self.text, self.dir)
            with _LOCK:
                _HANDLES.setdefault(key, h)
        return h

    @property
    def points(self) -> int:
        return self.handle().points

    def columns(self) -> List[str]:
        return self.handle().columns()

    def units(self) -> Dict[str, str]:
        """The unit of each column (``""`` where none is known): ``{"plant.m": "kg", ...}``."""
        h = self.handle()
        return dict(zip(h.columns(), h.units()))

    def header(self) -> List[str]:
        """The CSV header ``stiction sweep`` writes: each column with its unit, ``plant.m [kg]``."""
        return self.handle().header()


_HANDLES: Dict[str, Any] = {}
_LOCK = threading.Lock()


def run_chunk(study: Any, start: int, stop: int, threads: int = 0) -> Dict[str, Any]:
    """Evaluate points ``start..stop`` of ``study`` (a path, text or :class:`StudyRef`) into
    a dict of columns. Every row depends on its point alone, so any split of the points
    gathers into the same table as one local sweep, bit for bit. ``threads``: rayon threads
    inside the chunk (0: all cores; 1 under an engine that runs a task per core)."""
    return StudyRef.of(study).handle().run(int(start), int(stop), int(threads))


def chunks(n: int, chunk_size: int) -> List[tuple]:
    """``(start, stop)`` bounds of chunks of at most ``chunk_size`` points."""
    if chunk_size < 1:
        raise ValueError(f"chunk_size = {chunk_size}: allowed >= 1")
    return [(s, min(s + chunk_size, n)) for s in range(0, n, chunk_size)]


def assemble(columns: Sequence[str], parts: Sequence[Dict[str, Any]], as_frame: Optional[bool] = None):
    """Join chunk tables in point order: a pandas DataFrame (when pandas is installed and
    ``as_frame`` is not False) or a dict of arrays."""
    table: Dict[str, Any] = {}
    for c in columns:
        pieces = [p[c] for p in parts]
        if any(isinstance(x, list) for x in pieces):
            table[c] = np.array([v for x in pieces for v in list(x)], dtype=object)
        elif pieces:
            table[c] = np.concatenate(pieces)
        else:
            table[c] = np.empty(0)
    if as_frame is False:
        return table
    try:
        import pandas as pd
    except ImportError:
        if as_frame:
            raise
        return table
    return pd.DataFrame(table, columns=list(columns))


def sweep(study: Any, chunk_size: Optional[int] = None, as_frame: Optional[bool] = None, threads: int = 0):
    """Run a study (path or TOML text; ``study.base`` relative to its file) on this machine:
    every point in parallel (rayon), the rows in point order, as the CLI's ``stiction sweep``
    CSV has them: ``index``, the axis paths, the metrics, ``status``. Failing points are rows
    with their status. Returns a DataFrame (dict of arrays without pandas).

    ``chunk_size`` splits the work into calls of that many points (the GIL is released in
    each; the table is the same for any split)."""
    ref = StudyRef.of(study)
    h = ref.handle()
    n = h.points
    bounds = chunks(n, chunk_size) if chunk_size else [(0, n)]
    parts = [h.run(s, e, threads) for s, e in bounds]
    return assemble(h.columns(), parts, as_frame)
