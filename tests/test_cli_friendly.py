"""The command line a new user meets: --version, --quiet, templates that load, `geardyn
report DIR`, a `run` whose output is short and ends by naming report.html, paths named
once in errors, REXS notes summarised, and a notice before the slow compliance solve."""

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

import geardyn
from geardyn.cli import app

ROOT = Path(__file__).resolve().parents[1]
REXS = ROOT.parent / "shared" / "data" / "rexs" / "FVA-Industriegetriebe_2stufig_1-4.rexs"


def _run(args):
    return CliRunner().invoke(app, args)


def test_version():
    """`geardyn --version` prints the package version (it said "Missing command.")."""
    r = _run(["--version"])
    assert r.exit_code == 0
    assert r.stdout.strip() == f"geardyn {geardyn.__version__}"


def test_run_output_ends_with_report(bench_run):
    """The run prints the peaks, one short 'wrote N files' line (not 25 paths) and ends by
    naming report.html, which exists."""
    out = (bench_run.parent / f"{bench_run.name}.stdout.txt").read_text().strip().splitlines()
    assert out[-1] == f"report: {bench_run / 'report.html'}"
    assert (bench_run / "report.html").is_file()
    wrote = [line for line in out if line.startswith("wrote")]
    assert len(wrote) == 1 and len(wrote[0]) < 150
    assert str(bench_run) in wrote[0] and wrote[0].count(str(bench_run)) == 1


def test_quiet_run(tmp_path, examples_dir):
    """--quiet keeps the results (peaks, report path) and drops the 'wrote' line."""
    r = _run(["--quiet", "run", str(examples_dir / "benchmark.toml"), "-o", str(tmp_path),
              "--no-plots", "--set", "response.speed.count=50"])
    assert r.exit_code == 0, r.output
    assert "DTE m12: peak" in r.stdout
    assert not any(line.startswith("wrote") for line in r.stdout.splitlines())
    assert r.stdout.strip().splitlines()[-1].endswith("report.html")


@pytest.mark.parametrize("kind", ["gearbox", "study"])
def test_init_templates_load(tmp_path, kind):
    """`geardyn init > deck.toml` and `geardyn init study > study.toml` write commented
    decks that load as written (the study's base is deck.toml) and run."""
    from geardyn.deck import load_gearbox
    from geardyn.studies.spec import load_study

    deck = _run(["init"])
    assert deck.exit_code == 0 and deck.stdout.lstrip().startswith("#")
    (tmp_path / "deck.toml").write_text(deck.stdout)
    gb = load_gearbox(tmp_path / "deck.toml")
    assert set(gb.meshes) == {"m1"} and gb.response is not None
    if kind == "study":
        st = _run(["init", "study"])
        assert st.exit_code == 0
        (tmp_path / "study.toml").write_text(st.stdout)
        study = load_study(tmp_path / "study.toml")
        assert len(study.variants) == 6  # 3 bearing scales x 2 angles
    else:
        r = _run(["modes", str(tmp_path / "deck.toml"), "--count", "3", "--json"])
        assert r.exit_code == 0 and '"frequencies_hz"' in r.stdout


def test_init_bad_kind():
    """An unknown template is one line on stderr and exit 2."""
    r = _run(["init", "planetary"])
    assert r.exit_code == 2
    assert r.stderr.strip().count("\n") == 0 and "gearbox, study" in r.stderr


def test_report_command(bench_run):
    """`geardyn report DIR` rebuilds report.html from results.nc and summary.json alone."""
    target = bench_run / "report.html"
    target.unlink()
    r = _run(["report", str(bench_run)])
    assert r.exit_code == 0, r.output
    assert r.stdout.strip() == f"report: {target}"
    assert target.stat().st_size > 1_000_000  # plotly.js is inside


@pytest.mark.parametrize("make", ["missing", "empty", "corrupt", "old", "bad json"])
def test_report_command_bad_folder(tmp_path, make, bench_run):
    """A folder without usable results: one line naming it and what is wrong, exit 2, no
    traceback (a missing or empty folder, a results.nc that is not netCDF, one without mode
    shapes, a summary.json that is not JSON)."""
    import shutil

    import xarray as xr

    folder = tmp_path / "x"
    if make != "missing":
        folder.mkdir()
    if make in ("corrupt", "old", "bad json"):
        shutil.copy(bench_run / "summary.json", folder / "summary.json")
        shutil.copy(bench_run / "results.nc", folder / "results.nc")
    if make == "corrupt":
        (folder / "results.nc").write_text("not netCDF")
    if make == "old":
        ds = xr.load_dataset(bench_run / "results.nc").drop_vars("mode_shape")
        (folder / "results.nc").unlink()
        ds.to_netcdf(folder / "results.nc", engine="scipy")
    if make == "bad json":
        (folder / "summary.json").write_text("{")
    r = _run(["report", str(folder)])
    assert r.exit_code == 2
    err = r.stderr.strip()
    assert err.startswith("geardyn: error:") and "\n" not in err and str(folder) in err
    assert "Traceback" not in r.output


def test_file_errors_name_the_path_once(tmp_path):
    """'x.toml: x.toml: no such file' named the path twice; once is enough."""
    missing = tmp_path / "nothere.toml"
    for cmd in (["modes", str(missing)], ["study", str(missing)]):
        r = _run(cmd)
        assert r.exit_code == 2
        assert r.stderr.count(str(missing)) == 1, r.stderr


@pytest.mark.skipif(not REXS.is_file(), reason=f"REXS sample {REXS} not present")
def test_rexs_notes_summarised():
    """Loading a REXS file prints its warnings and one line counting the notes, instead of
    every note on every command; --verbose lists them all, --quiet none."""
    args = ["modes", str(REXS), "--overrides", str(ROOT / "examples/rexs/fva_overrides.toml"),
            "--count", "2", "--json"]
    brief = _run(args).stderr.strip().splitlines()
    full = _run(["--verbose", *args]).stderr.strip().splitlines()
    quiet = _run(["--quiet", *args]).stderr.strip()
    notes = [line for line in brief if not line.startswith("geardyn: rexs: warning")]
    assert len(notes) == 1 and re.search(r"\d+ mapping notes", notes[0])
    assert len(full) > len(brief) + 5
    assert quiet == ""


def test_compliance_notice(monkeypatch, tmp_path):
    """Before the finite element compliance solve (tens of seconds) the user is told what
    is computed and whether it is cached; nothing is printed when the cache answers, and
    the cached entry reads back equal. The solve itself is replaced by a small stand-in
    Influence: the test is about the notice and the cache."""
    import numpy as np

    from geardyn.contact import compliance
    from geardyn.notices import set_handler

    geo = geardyn.load(ROOT / "examples/draca2006/benchmark.toml").gears["g1"].geometry
    sec = compliance.section_of(geo, 0.0125, 207e9, 0.3)
    stand_in = compliance.Influence(sec, np.array([0.02, 0.03]), (0, 1),
                                    np.arange(16.0).reshape(2, 2, 2, 2), np.ones((2, 2)),
                                    np.array([1e-3, 2e-3]), 7)
    seen = []
    monkeypatch.setattr(compliance, "_solve", lambda _s, _refine: stand_in)
    set_handler(seen.append)
    try:
        assert compliance.influence(sec, cache=False).n_dof == 7
        assert len(seen) == 1 and "computing gear compliance" in seen[0]
        assert "30 teeth" in seen[0] and "not cached" in seen[0]
        first = compliance.influence(sec, cache=tmp_path)
        assert len(seen) == 2 and str(tmp_path) in seen[1]
        again = compliance.influence(sec, cache=tmp_path)  # from the cache: no notice
    finally:
        set_handler(None)
    assert len(seen) == 2
    assert again.offsets == first.offsets == (0, 1) and again.n_dof == 7
    assert np.array_equal(again.C, stand_in.C) and np.array_equal(again.h, stand_in.h)


def test_help_lists_new_commands():
    """`geardyn --help` names report and init (registered as plugins)."""
    r = _run(["--help"])
    assert r.exit_code == 0
    assert "report" in r.stdout and "init" in r.stdout


def test_frf_peaks_printed_with_units(examples_dir):
    """`geardyn frf` prints each resonance peak with the receptance's unit: rad/(N m) for a
    rotation per unit moment, m/(N m) for a translation per unit moment."""
    r = _run(["frf", str(examples_dir / "benchmark.toml"), "--load", "g1:theta_z",
              "--response", "g1:theta_z", "--response", "g2:x", "--count", "300"])
    assert r.exit_code == 0, r.output
    lines = r.stdout.strip().splitlines()
    assert re.search(r"\|H\| [0-9.e+-]+ rad/\(N m\) at [0-9.]+ Hz", lines[0])
    assert re.search(r"\|H\| [0-9.e+-]+ m/\(N m\) at [0-9.]+ Hz", lines[1])


def test_quiet_study(tmp_path, examples_dir):
    """--quiet on a study: no header or progress on stderr, no 'wrote' line; the counts and
    the report path stay."""
    r = _run(["-q", "study", str(examples_dir / "study-bearing-stiffness.toml"), "-o",
              str(tmp_path), "--executor", "serial", "--no-plots"])
    assert r.exit_code == 0, r.output
    assert r.stderr == ""
    lines = r.stdout.strip().splitlines()
    assert lines[0].startswith("5 variants: 5 ok") and lines[-1].startswith("report: ")
    assert not any(line.startswith("wrote") for line in lines)
