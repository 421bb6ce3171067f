"""Runs from Python against the CLI's JSON summaries, arrays, sources, `set` and errors."""

import json
import math
import threading

import numpy as np
import pytest

import stiction
from conftest import ROOT, run_cli

EXPERIMENTS = sorted((ROOT / "experiments").glob("*.toml"))


def same(a, b, where=""):
    """Equal JSON values, NaN equal to NaN (the CLI writes non-finite numbers as null)."""
    if isinstance(a, float) and isinstance(b, float):
        assert a == b or (math.isnan(a) and math.isnan(b)), f"{where}: {a} != {b}"
    elif isinstance(a, dict):
        assert a.keys() == b.keys(), f"{where}: keys {sorted(a)} != {sorted(b)}"
        for k in a:
            same(a[k], b[k], f"{where}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), f"{where}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b)):
            same(x, y, f"{where}[{i}]")
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def test_every_shipped_experiment_equals_the_cli_summary(cli, tmp_path):
    assert len(EXPERIMENTS) >= 20
    for exp in EXPERIMENTS:
        out = tmp_path / exp.stem
        run_cli(cli, "run", str(exp), "--out", str(out), "--format", "json", "--quiet", "--set", "output.plots=[]")
        results = stiction.run_all(exp)
        for r in results:
            ref = json.loads((out / f"{r.run}.json").read_text())
            got = r.summary
            for key in ("status", "events", "analysis", "final_state", "friction", "t_reached", "warnings"):
                same(got[key], ref[key], f"{exp.name} {r.run} {key}")
            assert got["stats"]["accepted_steps"] == ref["stats"]["accepted_steps"], exp.name
            assert r.status == ref["status"]["name"]
            # the arrays are the recorded columns: same names and units as the CLI's
            assert [(c["name"], c["unit"]) for c in ref["columns"]] == list(r.units.items())


def test_arrays_have_dtype_shape_and_units():
    r = stiction.run(ROOT / "experiments" / "lugre_stick_slip.toml")
    assert r.success
    n = len(r.t)
    assert n > 1000
    for name, a in r.columns.items():
        assert a.dtype == np.float64 and a.shape == (n,), name
        assert a.flags["C_CONTIGUOUS"] and a.flags["OWNDATA"] is not None
    assert np.all(np.diff(r.t) > 0)
    assert r.units["t"] == "s" and r.units["x"] == "m" and r.units["v"] == "m/s" and r.units["friction"] == "N"
    ev = r.events
    assert ev.dtype.names == ("t", "kind", "index")
    assert len(ev) == r.summary["events"]["kept"] > 0
    assert np.all(np.diff(ev["t"]) >= 0)
    assert set(ev["kind"]) <= set(r.summary["events"]["by_kind"])
    # the period analysis is the typed result, as a dict
    assert r.analyses["period"]["period_s"] > 0
    df = r.to_pandas()
    assert list(df.columns) == list(r.columns) + ["run"] and len(df) == n
    with pytest.raises(KeyError, match="columns: t, x"):
        r["nope"]


def test_path_text_and_dict_sources_give_the_same_run():
    path = ROOT / "experiments" / "coulomb_oscillator.toml"
    text = path.read_text()
    import tomllib

    doc = tomllib.loads(text)
    a, b, c = stiction.run(path), stiction.run(text), stiction.run(doc)
    for r in (b, c):
        assert r.status == a.status
        for k in a.columns:
            np.testing.assert_array_equal(r[k], a[k])


def test_set_by_dict_and_by_list_agree_and_change_the_run():
    path = ROOT / "experiments" / "coulomb_oscillator.toml"
    base = stiction.run(path)
    a = stiction.run(path, set={"plant.m": 2.0, "friction.fc": np.float64(0.5)})
    b = stiction.run(path, set=["plant.m=2.0", "friction.fc=0.5"])
    np.testing.assert_array_equal(a["x"], b["x"])
    assert not np.array_equal(a["x"], base["x"]) or len(a.t) != len(base.t)
    assert a.params["parameters"]["fc"]["value"] == 0.5
    # the same change through the Rust API's document: to_toml shows it
    assert "m = 2.0" in stiction.to_toml(path, set={"plant.m": 2.0})


def test_spec_errors_carry_path_line_and_message(tmp_path):
    path = ROOT / "experiments" / "coulomb_oscillator.toml"
    with pytest.raises(stiction.SpecError) as e:
        stiction.run(path, set={"plant.m": -1.0})
    assert isinstance(e.value, ValueError)
    assert e.value.path == "plant.m" and "out of range" in e.value.message
    bad = tmp_path / "bad.toml"
    bad.write_text(path.read_text().replace("[plant]", "[plant]\nmass = 3"))
    with pytest.raises(stiction.SpecError) as e:
        stiction.run(bad)
    assert e.value.line is not None and e.value.line > 0 and "mass" in str(e.value)
    with pytest.raises(stiction.SpecError, match="cannot read"):
        stiction.run(tmp_path / "missing.toml")
    with pytest.raises(TypeError, match="plant.m"):
        stiction.run(path, set={"plant.m": object()})
    with pytest.raises(stiction.SpecError, match="no \\[\\[variant\\]\\] named"):
        stiction.run(path, variant="nope")


def test_a_numerical_failure_is_a_status_not_an_exception():
    path = ROOT / "experiments" / "lugre_stick_slip.toml"
    r = stiction.run(path, set={"solver.max_steps": 10})
    assert r.status == "max_steps" and not r.success
    assert len(r.t) >= 1


def test_variants_run_in_file_order_with_a_run_column():
    rs = stiction.run_all(ROOT / "experiments" / "solver_dependence.toml")
    assert [r.run for r in rs] == ["solver_dependence", "solver_dependence-euler", "solver_dependence-tanh"]
    df = rs.to_pandas()
    assert list(df["run"].unique()) == [r.run for r in rs]
    v = stiction.run(ROOT / "experiments" / "solver_dependence.toml", variant="euler")
    np.testing.assert_array_equal(v["x"], rs[1]["x"])


def test_two_threads_give_the_serial_results_and_the_gil_is_released():
    files = [ROOT / "experiments" / f for f in ("lugre_stick_slip.toml", "pid_coulomb_stick_slip.toml")]
    serial = [stiction.run(f) for f in files]
    out = [None, None]

    def work(i):
        out[i] = stiction.run(files[i])

    ts = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in ts:
        t.start()
    for t in ts:
        t.join()
    for s, p in zip(serial, out):
        for k in s.columns:
            np.testing.assert_array_equal(s[k], p[k])
    # while a long run goes on in another thread, this thread keeps running Python
    long = ROOT / "experiments" / "lugre_stick_slip.toml"
    t = threading.Thread(target=stiction.run, args=(long,), kwargs={"set": {"experiment.t_end": 3000.0}})
    ticks = 0
    t.start()
    while t.is_alive():
        ticks += 1
    assert ticks > 1000, f"the main thread ran only {ticks} times during the run: GIL held"


def test_catalog_lists_models_and_tables():
    names = [m["name"] for m in stiction.models()]
    assert {"coulomb", "lugre", "maxwell_slip", "gms"} <= set(names)
    lugre = next(m for m in stiction.models() if m["name"] == "lugre")
    assert {p["name"] for p in lugre["parameters"]} >= {"sigma0", "sigma1", "fc", "fs", "vs"}
    assert all(p["unit"] for p in lugre["parameters"])
    mass = stiction.params("plant.mass")
    assert len(mass) == 1 and [p["name"] for p in mass[0]["parameters"]] == ["m", "k"]
    assert {t["type"] for t in stiction.params("controller")} >= {"pid", "reset_integral"}
    with pytest.raises(ValueError, match="sections: "):
        stiction.params("plnt")
    ps = stiction.parameters(ROOT / "experiments" / "lugre_stick_slip.toml")
    assert any(p["path"] == "friction.sigma0" and p["unit"] == "N/m" for p in ps)


def test_xarray_and_plot_views_carry_the_units():
    xr = pytest.importorskip("xarray")
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    r = stiction.run(ROOT / "experiments" / "lugre_stick_slip.toml")
    ds = r.to_xarray()
    assert isinstance(ds, xr.Dataset)
    assert ds["v"].attrs["units"] == "m/s" and ds["t"].attrs["units"] == "s"
    np.testing.assert_array_equal(ds["x"].values, r["x"])
    ax = r.plot("x", "v")
    assert ax.get_xlabel() == "t [s]"
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["x [m]", "v [m/s]"]
