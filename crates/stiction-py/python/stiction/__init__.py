"""stiction — friction in feedback-controlled drives, from Python.

The Rust library's experiment API, studies and identification; every call runs with the GIL
released and parallel inside (rayon). Units are SI throughout: positions [m], velocities
[m/s], forces [N], times [s] (rotary plants: [rad], [rad/s], [N m]).

>>> import stiction
>>> r = stiction.run("experiments/lugre_stick_slip.toml", set={"plant.k": 3.0})
>>> r.status, r.t.shape, r.units["v"]
('success', (...,), 'm/s')

A ``source`` is a path to an experiment file, a TOML text, or a dict of the same tables.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Optional, Union

from . import _stiction
from ._fit import FitResult, ModelFit
from ._result import Result, Results
from ._source import classify, read_with_dir
from ._study import StudyRef, run_chunk, sweep
from ._stiction import SpecError

__version__ = _stiction.__version__
__all__ = [
    "run", "run_all", "sweep", "fit", "models", "params", "parameters", "to_toml",
    "Result", "Results", "FitResult", "ModelFit", "SpecError", "StudyRef", "run_chunk",
]

Source = Union[str, "os.PathLike[str]", Dict[str, Any]]
Set = Union[Dict[str, Any], List[str], None]


def run(source: Source, set: Set = None, variant: Optional[str] = None) -> Result:
    """Run an experiment (its base run, or the ``[[variant]]`` named ``variant``).

    ``set`` changes any parameter by its path before the run: a dict
    ``{"plant.m": 2.0, "friction.sigma0": 1e5}`` or a list ``["plant.m=2.0"]`` (TOML
    values, as the CLI's ``--set``). Bad input raises :class:`SpecError` (a ``ValueError``)
    naming the field; numerical trouble is ``Result.status``, never an exception.
    """
    kind, value = classify(source)
    return Result(_stiction.run(kind, value, set, variant, False)[0])


def run_all(source: Source, set: Set = None) -> Results:
    """Run the base and every ``[[variant]]`` (in file order)."""
    kind, value = classify(source)
    return Results(Result(h) for h in _stiction.run(kind, value, set, None, True))


def parameters(source: Source, set: Set = None, variant: Optional[str] = None) -> List[Dict[str, Any]]:
    """Every numeric parameter of a run by path (for ``set``), with value, unit, allowed
    range and meaning."""
    kind, value = classify(source)
    keys = ("path", "value", "unit", "min", "max", "doc")
    return [dict(zip(keys, row)) for row in _stiction.parameters(kind, value, set, variant)]


def to_toml(source: Source, set: Set = None) -> str:
    """The experiment document after ``set``, as TOML text (e.g. to save a dict)."""
    kind, value = classify(source)
    return _stiction.to_toml_text(kind, value, set, None)


def models() -> List[Dict[str, Any]]:
    """Every friction model (``[friction] model = NAME``): name, kind (static/dynamic),
    summary with its equation, and default parameters (name, unit, default, allowed
    range, meaning)."""
    return _stiction.models()


def params(section: Optional[str] = None) -> List[Dict[str, Any]]:
    """The parameter tables of experiment files (``stiction params``): each has
    ``section``, ``type`` and ``parameters``. ``section`` filters: ``"plant"``,
    ``"controller"``, ``"input"``, ``"sampling"``, ... or ``"plant.mass"`` for one type;
    ``"friction"`` lists the friction models (as :func:`models`)."""
    if section == "friction":
        return [{"section": "friction", "type": m["name"], "parameters": m["parameters"]} for m in models()]
    tables = _stiction.tables()
    if section is None:
        return tables
    sec, _, typ = section.partition(".")
    out = [
        t for t in tables
        if sec in [s.strip() for s in t["section"].split("/")] and (not typ or t["type"] == typ)
    ]
    if not out:
        known = sorted({s.strip() for t in tables for s in t["section"].split("/")} | {"friction"})
        raise ValueError(f"params: no section {section!r}; sections: {', '.join(known)}")
    return out


def fit(source: Union[str, "os.PathLike[str]"]) -> FitResult:
    """Run a fit file (``stiction fit``): every ``[[model]]`` fitted to the measured data,
    with standard errors, 95 % intervals and a verdict. ``source`` is a path (data paths
    relative to it) or a TOML text (data paths relative to the current folder)."""
    kind, value = classify(source)
    if kind == "dict":
        raise TypeError("fit: give a path or a TOML text")
    base = None if kind == "path" else os.getcwd()
    report, series = _stiction.fit(kind, value, base)
    return FitResult(report, series)
