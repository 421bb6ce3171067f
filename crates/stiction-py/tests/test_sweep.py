"""Studies from Python against the CLI's CSV; chunked, Dask and local sweeps bit-identical."""

import csv
import math

import numpy as np
import pytest

import stiction
from conftest import ROOT, run_cli

STUDIES = ["lugre_rig_k_vp.toml", "pd_coulomb_rest_set.toml"]


def small_study(tmp_path, n=7):
    """The shipped PD + Coulomb rest-set study on an n x n grid (a quick one), as a file."""
    text = (ROOT / "studies" / "pd_coulomb_rest_set.toml").read_text()
    text = text.replace('base = "../experiments/pd_coulomb.toml"', f'base = "{ROOT / "experiments" / "pd_coulomb.toml"}"')
    text = text.replace("n = 31", f"n = {n}").replace('"experiment.t_end" = 30.0', '"experiment.t_end" = 10.0')
    p = tmp_path / "small.toml"
    p.write_text(text)
    return p


def cli_rows(cli, study, out):
    run_cli(cli, "sweep", str(study), "--out", str(out), "--quiet")
    name = study.stem
    files = list(out.glob("*.csv"))
    assert files, f"no CSV from the CLI sweep of {name}"
    with open(files[0], newline="") as f:
        return list(csv.reader(f))


def cell_equal(py, text):
    """A Python cell equals the CLI's text cell: floats exactly (the CSV writes the shortest
    round-trip form), labels as text."""
    if isinstance(py, str):
        return py == text
    x = float(text)
    return (math.isnan(x) and math.isnan(py)) or float(py) == x


@pytest.mark.parametrize("name", STUDIES)
def test_a_sweep_from_python_equals_the_cli_csv(cli, tmp_path, name):
    study = ROOT / "studies" / name
    rows = cli_rows(cli, study, tmp_path / "out")
    df = stiction.sweep(study)
    header, body = rows[0], rows[1:]
    # the CSV names each column with its unit where one is known; the frame keeps the names
    ref = stiction.StudyRef.of(study)
    assert header == ref.header()
    units = ref.units()
    assert header == [f"{c} [{units[c]}]" if units[c] else c for c in df.columns]
    header = list(df.columns)
    assert len(df) == len(body) > 10
    for i, rec in enumerate(body):
        for c, text in zip(header, rec):
            assert cell_equal(df[c].iloc[i], text), f"row {i} column {c}: {df[c].iloc[i]!r} vs {text!r}"
    assert df["index"].dtype == np.int64


def test_any_chunking_gives_the_same_table(tmp_path):
    study = small_study(tmp_path)
    whole = stiction.sweep(study, as_frame=False)
    for size in (1, 7, 50):
        part = stiction.sweep(study, chunk_size=size, as_frame=False, threads=1)
        assert part.keys() == whole.keys()
        for k in whole:
            assert np.array_equal(part[k], whole[k], equal_nan=whole[k].dtype != object), k
    # run_chunk is a plain function of (study, start, stop)
    ref = stiction.StudyRef.of(study)
    c = stiction.run_chunk(ref, 3, 9)
    assert list(c["index"]) == list(range(3, 9))
    with pytest.raises(ValueError, match="allowed 0 <= start <= stop"):
        stiction.run_chunk(ref, 5, ref.points + 1)


def test_the_dask_sweep_equals_the_local_one(tmp_path):
    distributed = pytest.importorskip("distributed")
    import stiction.dask

    study = small_study(tmp_path, 9)
    local = stiction.sweep(study)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as lc:
        with distributed.Client(lc) as client:
            remote = stiction.dask.sweep(client, study, chunk_size=10)
    assert list(remote.columns) == list(local.columns)
    assert len(remote) == len(local)
    for c in local.columns:
        a, b = local[c].to_numpy(), remote[c].to_numpy()
        if a.dtype.kind == "f":
            assert np.array_equal(a.view(np.int64), b.view(np.int64)), c  # bit for bit
        else:
            assert list(a) == list(b), c


def test_a_bad_study_is_a_spec_error(tmp_path):
    text = (ROOT / "studies" / "lugre_rig_k_vp.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text)  # its base is relative: not found beside the copy
    with pytest.raises(stiction.SpecError, match="study.base"):
        stiction.sweep(bad)
    with pytest.raises(stiction.SpecError):
        stiction.sweep(text.replace("[[axis]]", "[[axes]]", 1))
