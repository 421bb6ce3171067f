"""How a ``source`` argument is read: a path, a TOML text or a dict."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Tuple


def classify(source: Any) -> Tuple[str, Any]:
    """``("path", str)``, ``("text", str)`` or ``("dict", dict)`` for the Rust side.

    A ``str`` is TOML text when it contains a newline or a ``[`` or ``=`` (no file name
    of ours does), and a path otherwise; ``pathlib.Path`` objects are paths.
    """
    if isinstance(source, dict):
        return "dict", source
    if isinstance(source, os.PathLike):
        return "path", os.fspath(source)
    if isinstance(source, str):
        if "\n" in source or "[" in source or "=" in source:
            return "text", source
        return "path", source
    raise TypeError(
        f"source: a path, a TOML text or a dict, not {type(source).__name__}"
    )


def read_with_dir(source: Any) -> Tuple[str, str]:
    """The text of a file-like source (a study or fit) and the folder its relative paths
    start from: the file's folder, or the current folder for a text."""
    kind, value = classify(source)
    if kind == "path":
        p = Path(value)
        try:
            return p.read_text(encoding="utf-8"), str(p.resolve().parent)
        except OSError as e:
            from ._stiction import SpecError

            err = SpecError(f"{p}: cannot read: {e.strerror or e}")
            err.path, err.line, err.message = "", None, str(err)
            raise err from None
    if kind == "dict":
        raise TypeError("a study or fit is given as a path or a TOML text")
    return value, os.getcwd()
