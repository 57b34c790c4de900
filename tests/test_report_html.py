"""report.html as written (no browser): one self-contained file (plotly.js inline, no
script or style fetched from the network), every section and figure present, the model's
provenance shown; a study gets its own report with a sortable table of variants (and a
study.nc with units and long names); and plotly is imported only when a report is
written."""

import json
import re

import xarray as xr

FIGURES = ["fig-dte", "fig-mesh_force", "fig-bearing_radial", "fig-bearing_axial",
           "fig-campbell", "fig-colourmap", "fig-frf", "fig-ste", "mode-viewer"]


def test_run_report_self_contained(bench_run):
    """No <script src> or <link href> to anywhere (the file must open offline), plotly.js
    inline, every figure div and table there, and the provenance of results.nc shown."""
    text = (bench_run / "report.html").read_text(encoding="utf-8")
    assert not re.search(r"<script[^>]+src=", text)
    assert not re.search(r"<link[^>]+href=", text)
    assert "plotly.js v" in text[:200_000]  # the library itself, inline in <head>
    for fid in FIGURES:
        assert f'id="{fid}"' in text, fid
    for tid in ("model-table", "dte-peaks", "bearing-peaks", "gear-table", "modes-table"):
        assert f'id="{tid}"' in text, tid
    with xr.open_dataset(bench_run / "results.nc") as ds:
        assert ds.attrs["deck_sha256"] in text
        assert ds.attrs["geardyn_version"] in text


def test_run_report_mode_data(bench_run):
    """The viewer's data are the stored shapes: one entry per flexible mode (up to 30)
    with the stored frequency, nodes at the stored positions."""
    text = (bench_run / "report.html").read_text(encoding="utf-8")
    m = re.search(r'<script type="application/json" id="mode-data">(.*?)</script>', text, re.S)
    data = json.loads(m.group(1))
    ds = xr.load_dataset(bench_run / "results.nc")
    flex = [k for k in range(ds.sizes["mode"]) if not ds["rigid"].values[k]][:30]
    assert [d["n"] for d in data["modes"]] == [k + 1 for k in flex]
    assert data["modes"][0]["f"] == float(ds["natural_frequency"].values[flex[0]])
    assert len(data["nodes"]) == ds.sizes["node"]
    assert {g["name"] for g in data["gears"]} == {"g1", "g2", "g3", "g4"}
    assert len(data["bearings"]) == 6


def test_study_report(tmp_path, examples_dir):
    """`geardyn study` writes report.html: a figure per parameter, overlays, and a sortable
    variants table with one row per variant."""
    from typer.testing import CliRunner

    from geardyn.cli import app

    base = (examples_dir / "benchmark.toml").as_posix()
    (tmp_path / "s.toml").write_text(
        f'name = "angles"\nbase = "{base}"\nbase_set = {{ "response.speed.count" = 40 }}\n'
        '[[parameters]]\npath = "meshes.m34.alpha"\nvalues = ["72 deg", "96 deg", "120 deg"]\n')
    r = CliRunner().invoke(app, ["study", str(tmp_path / "s.toml"), "-o", str(tmp_path / "o"),
                                 "--executor", "serial", "--no-plots"])
    assert r.exit_code == 0, r.output
    assert r.stdout.strip().splitlines()[-1] == f"report: {tmp_path / 'o' / 'report.html'}"
    text = (tmp_path / "o" / "report.html").read_text(encoding="utf-8")
    assert 'id="fig-param-0"' in text and 'id="fig-overlay-dte-m12"' in text
    table = re.search(r'<table id="variants-table" class="sortable">(.*?)</table>', text, re.S)
    assert table and table.group(1).count("<tr>") == 1 + 3
    assert "meshes.m34.alpha (deg)" in text  # the parameter axis names the unit
    with xr.open_dataset(tmp_path / "o" / "study.nc") as ds:  # study.nc describes itself too
        missing = [n for n in list(ds.data_vars) + list(ds.coords)
                   if not ds[n].attrs.get("units") or not ds[n].attrs.get("long_name")]
        assert missing == []
        assert ds["dte"].attrs["units"] == "m" and ds.attrs["geardyn_version"]


def test_plotly_is_lazy():
    """Importing the report package does not import plotly (only writing a report does)."""
    import subprocess
    import sys

    code = ("import geardyn.report_html, geardyn.cli.report, sys; "
            "print('plotly' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.strip()
    assert out == "False"


def test_study_overlay_keeps_a_spread_of_curves(tmp_path, examples_dir, monkeypatch):
    """A study with more ok variants than an overlay draws (MAX_OVERLAY_CURVES, patched
    to 3 here) shows that many curves per overlay, spread over the colour parameter's
    range (its lowest and highest variant included), and says so in the title; the
    curves are stored in single precision with the evenly spaced speeds as x0 and dx."""
    from geardyn.report_html import study as rs
    from geardyn.studies.runner import run_study
    from geardyn.studies.spec import load_study

    base = (examples_dir / "benchmark.toml").as_posix()
    (tmp_path / "s.toml").write_text(
        f'name = "angles"\nbase = "{base}"\nbase_set = {{ "response.speed.count" = 20 }}\n'
        '[[parameters]]\npath = "meshes.m34.alpha"\n'
        'values = ["96 deg", "72 deg", "120 deg", "84 deg", "108 deg"]\n')
    run = run_study(load_study(tmp_path / "s.toml"), tmp_path / "o", executor="serial",
                    plots=False, html=False)
    monkeypatch.setattr(rs, "MAX_OVERLAY_CURVES", 3)
    html = rs.overlay_figures(run.dataset)
    first = html.split('id="fig-overlay-')[1]  # the first overlay's div and script
    names = re.findall(r'"name":"([^"]*)"', first)
    assert len(names) == 3, names
    assert any("72" in n for n in names) and any("120" in n for n in names), names
    assert "3 of 5 variants; every curve is in study.nc" in first
    assert '"dtype":"f4"' in first and '"x0":' in first and '"dx":' in first
    monkeypatch.setattr(rs, "MAX_OVERLAY_CURVES", 200)
    every = rs.overlay_figures(run.dataset).split('id="fig-overlay-')[1]
    assert len(re.findall(r'"name":"([^"]*)"', every)) == 5 and " of 5 variants" not in every
