"""Identification from Python equals the CLI's fit report; errors name the field."""

import json
import textwrap

import numpy as np
import pytest

import stiction
from conftest import ROOT, run_cli

FIT = textwrap.dedent(
    """
    [fit]
    name = "py_ms"
    mode = "prescribed"
    max_iter = 12
    rtol = 1e-7

    [data]
    file = "{data}"
    columns = {{ t = "Time [s]", x = "Position [mm]", f = "Friction [uN]" }}
    scale = {{ x = 1e-3, f = 1e-6 }}
    flip = ["f"]
    fit = [10.0, 50.0]
    validate = [50.0, 60.0]
    warmup = 2.0
    decimate = 2

    [[model]]
    label = "ms"
    friction = {{ model = "maxwell_slip", k = [2e5, 3e4], w = [1.2, 1.2], sigma2 = 0.0 }}
    free = ["friction.k1", "friction.k2", "friction.w1", "friction.w2"]
    """
)


def test_a_fit_from_python_equals_the_cli_report(cli, tmp_path):
    data = ROOT / "data" / "tribometer" / "reciprocating_5N.tsv"
    path = tmp_path / "py_ms.toml"
    path.write_text(FIT.format(data=data))
    run_cli(cli, "fit", str(path), "--out", str(tmp_path / "out"), "--no-plots", "--quiet")
    ref = json.loads((tmp_path / "out" / "py_ms.fit.json").read_text())
    res = stiction.fit(path)
    m = res["ms"]
    assert res.mode == "prescribed" and len(res.models) == 1
    ref_m = ref["models"][0]
    for p in ref_m["parameters"]:
        assert m.parameters[p["path"]]["value"] == p["value"], p["path"]
        assert m.parameters[p["path"]]["se"] == p["se"], p["path"]
    assert m.status == ref_m["status"]
    assert m.goodness["nrmse"] == ref_m["fit"]["nrmse"]
    # the fit is a real one: the two-element Maxwell-slip force follows the measurement within 10 % of its range
    assert m.goodness["nrmse"] < 0.1 and m.validation["nrmse"] < 0.1
    s = m.series
    assert s["t"].shape == s["measured"].shape == s["model"].shape and len(s["t"]) > 100
    assert np.all(np.isfinite(m.residual))
    table = m.to_pandas()
    assert set(table["path"]) == set(m.values) and (table["se"] > 0).all()
    # a text source reads its data relative to the current folder (absolute here)
    again = stiction.fit(path.read_text())
    assert again["ms"].values == m.values


def test_a_bad_fit_names_the_field(tmp_path):
    data = ROOT / "data" / "tribometer" / "reciprocating_5N.tsv"
    text = FIT.format(data=data).replace('mode = "prescribed"', 'mode = "statik"')
    with pytest.raises(stiction.SpecError, match="statik"):
        stiction.fit(text)
    text = FIT.format(data=data).replace('t = "Time [s]"', 't = "Zeit"')
    with pytest.raises(stiction.SpecError, match="Zeit"):
        stiction.fit(text)
