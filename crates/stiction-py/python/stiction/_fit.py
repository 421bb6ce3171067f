"""Identification results."""

from __future__ import annotations

import json
from typing import Any, Dict, List

import numpy as np


class ModelFit:
    """One ``[[model]]``'s fit: parameters with standard errors and 95 % intervals, the
    verdict on what the data can determine, goodness on the fit and validation windows, and
    the measured and modelled signal (``series``: ``t``, ``x``, ``v``, ``measured``,
    ``model`` as arrays; ``fit``/``validation`` sample ranges)."""

    def __init__(self, d: Dict[str, Any], series: Dict[str, Any]) -> None:
        self.raw = d
        self.label: str = d["label"]
        self.model: str = d["model"]
        self.status: str = d["status"]
        self.verdict: Dict[str, Any] = d["verdict"]
        self.statistics: Dict[str, Any] = d["statistics"]
        self.goodness: Dict[str, Any] = d["fit"]
        self.validation = d.get("validation")
        self.optimiser: Dict[str, Any] = d["optimiser"]
        self.fitted: Dict[str, Any] = d["fitted"]
        self.series = series
        self.parameters: Dict[str, Dict[str, Any]] = {p["path"]: p for p in d["parameters"]}

    @property
    def values(self) -> Dict[str, float]:
        """Fitted value of each free parameter by path."""
        return {k: p["value"] for k, p in self.parameters.items()}

    @property
    def se(self) -> Dict[str, float]:
        """Standard error of each free parameter by path (inf where not determined)."""
        return {k: p["se"] for k, p in self.parameters.items()}

    @property
    def residual(self) -> np.ndarray:
        return self.series["measured"] - self.series["model"]

    def to_pandas(self):
        """The parameter table: path, unit, start, value, se, ci95_lo, ci95_hi, at_bound."""
        import pandas as pd

        rows = [
            {
                "path": p["path"], "unit": p["unit"], "start": p["start"], "value": p["value"],
                "se": p["se"], "ci95_lo": p["ci95"][0], "ci95_hi": p["ci95"][1],
                "at_bound": p["at_bound"],
            }
            for p in self.parameters.values()
        ]
        return pd.DataFrame(rows)

    def __repr__(self) -> str:
        vals = ", ".join(f"{k}={v:.6g}" for k, v in self.values.items())
        return f"<stiction.ModelFit {self.label} ({self.model}) {self.status}: {vals}>"


class FitResult:
    """Every model's fit of one fit file (``models`` in file order; ``report`` the JSON the
    CLI writes as ``NAME.fit.json``)."""

    def __init__(self, report_json: str, series: List[Dict[str, Any]]) -> None:
        self.report: Dict[str, Any] = json.loads(report_json)
        self.name: str = self.report["name"]
        self.mode: str = self.report["mode"]
        self.data: Dict[str, Any] = self.report["data"]
        self.models: List[ModelFit] = [ModelFit(m, s) for m, s in zip(self.report["models"], series)]

    def __getitem__(self, label: str) -> ModelFit:
        for m in self.models:
            if m.label == label:
                return m
        raise KeyError(f"no model {label!r}; models: {', '.join(m.label for m in self.models)}")

    def __repr__(self) -> str:
        return f"<stiction.FitResult {self.name} ({self.mode}): {[m.label for m in self.models]}>"
