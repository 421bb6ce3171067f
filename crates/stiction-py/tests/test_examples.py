"""The Python examples run as a user runs them and draw their figures."""

import subprocess
import sys

import pytest

from conftest import ROOT

pytest.importorskip("matplotlib")


@pytest.mark.parametrize(
    "script, png, says",
    [
        ("lugre_stick_slip.py", "lugre_stick_slip_python.png", "steady cycles"),
        ("sweep_dask.py", "lugre_rig_k_vp_dask.png", "120 points (0 failed)"),
    ],
)
def test_example_runs_and_writes_its_figure(tmp_path, script, png, says):
    p = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "python" / script), "--out", str(tmp_path)],
        capture_output=True, text=True, timeout=600,
    )
    assert p.returncode == 0, p.stderr
    assert says in p.stdout, p.stdout
    out = tmp_path / png
    assert out.exists() and out.stat().st_size > 20_000  # a drawn figure, not an empty canvas
