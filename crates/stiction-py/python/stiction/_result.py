"""Run results as numpy arrays, with pandas/xarray/matplotlib views where installed."""

from __future__ import annotations

import json
from functools import cached_property
from typing import Any, Dict, Iterator, List

import numpy as np


class Result:
    """One run: time ``t`` [s] and every recorded column by name, as float64 arrays.

    ``r["v"]`` or ``r.columns["v"]`` is the velocity column; ``r.units["v"]`` its unit.
    ``status`` is ``"success"`` or a numerical status (``"max_steps"``, ``"nonfinite"``,
    ...); a failed run is a status, never an exception. ``summary`` is the JSON summary
    ``stiction run`` writes (events, statistics, friction parameters, analyses).
    """

    def __init__(self, handle: Any) -> None:
        self._handle = handle
        cols = handle.take_columns()
        self.columns: Dict[str, np.ndarray] = {name: arr for name, _, arr in cols}
        self.units: Dict[str, str] = {name: unit for name, unit, _ in cols}
        self.status: str = handle.status
        self.run: str = handle.run

    @property
    def t(self) -> np.ndarray:
        """Recorded times [s]."""
        return self.columns["t"]

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.columns[name]
        except KeyError:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}") from None

    def __contains__(self, name: str) -> bool:
        return name in self.columns

    @cached_property
    def summary(self) -> Dict[str, Any]:
        """The run's summary (the CLI's JSON), parsed on first use."""
        return json.loads(self._handle.summary_json())

    @property
    def success(self) -> bool:
        return self.status == "success"

    @property
    def stats(self) -> Dict[str, Any]:
        """Solver statistics: accepted/rejected steps, rhs evaluations, wall time [s]."""
        return self.summary["stats"]

    @property
    def params(self) -> Dict[str, Any]:
        """The friction model and its resolved parameters (value, unit)."""
        return self.summary["friction"]

    @property
    def analyses(self) -> Dict[str, Any]:
        """Typed analysis results by analysis name (period, breakaway, frf, ...)."""
        return self.summary.get("analysis", {})

    @property
    def warnings(self) -> List[str]:
        return self.summary.get("warnings", [])

    @property
    def final_state(self) -> np.ndarray:
        return np.asarray(self.summary["final_state"], dtype=float)

    @cached_property
    def events(self) -> np.ndarray:
        """Kept events as a structured array with fields ``t`` [s], ``kind``, ``index``
        (the guard that fired); ``summary["events"]["count"]`` counts all of them."""
        t, kind, index = self._handle.events()
        width = max([len(k) for k in kind] + [1])
        out = np.empty(len(t), dtype=[("t", "f8"), ("kind", f"U{width}"), ("index", "i8")])
        out["t"], out["kind"], out["index"] = t, kind, index
        return out

    def to_pandas(self):
        """A DataFrame with one column per signal and a ``run`` column."""
        import pandas as pd

        df = pd.DataFrame(self.columns)
        df["run"] = self.run
        return df

    def to_xarray(self):
        """An ``xarray.Dataset`` over ``t`` with units as attributes (needs xarray)."""
        import xarray as xr

        data = {
            k: ("t", v, {"units": self.units[k]}) for k, v in self.columns.items() if k != "t"
        }
        return xr.Dataset(data, coords={"t": ("t", self.t, {"units": "s"})})

    def plot(self, *names: str, ax=None):
        """Plot columns (all states and outputs by default) over time (needs matplotlib)."""
        import matplotlib.pyplot as plt

        names = names or tuple(k for k in self.columns if k != "t")
        if ax is None:
            _, ax = plt.subplots()
        for k in names:
            ax.plot(self.t, self[k], label=f"{k} [{self.units[k]}]")
        ax.set_xlabel("t [s]")
        ax.legend()
        ax.set_title(f"{self.summary['experiment']} ({self.run})")
        return ax

    def __repr__(self) -> str:
        n = len(self.t) if "t" in self.columns else 0
        return f"<stiction.Result run={self.run!r} status={self.status!r} rows={n} columns={list(self.columns)}>"


class Results(list):
    """The runs of an experiment with variants (base first), as a list of :class:`Result`."""

    def to_pandas(self):
        """All runs in one DataFrame, told apart by the ``run`` column."""
        import pandas as pd

        return pd.concat([r.to_pandas() for r in self], ignore_index=True)

    def __iter__(self) -> Iterator[Result]:
        return super().__iter__()
