"""Shared fixtures: the repository root and the CLI built from the same sources."""

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def cli() -> Path:
    """The `stiction` binary (STICTION_BIN, or target/release/stiction, built if absent)."""
    exe = Path(os.environ.get("STICTION_BIN", ROOT / "target" / "release" / "stiction"))
    if not exe.exists():
        subprocess.run(["cargo", "build", "--release", "-p", "stiction-cli"], cwd=ROOT, check=True)
    return exe


def run_cli(cli: Path, *args: str) -> subprocess.CompletedProcess:
    p = subprocess.run([str(cli), *args], capture_output=True, text=True)
    assert p.returncode in (0, 1), f"stiction {' '.join(args)} failed: {p.stderr}"
    return p
