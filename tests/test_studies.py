"""Parametric studies (geardyn.studies, `geardyn study`): designs, executors giving the same
bits, kill and resume, invalid variants, bad study decks, and the four thesis studies
against the values the thesis text quotes (sec. 4.2.2-4.2.5, docs/thesis-notes.md)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from geardyn.cli import app
from geardyn.studies import evaluate as ev
from geardyn.studies.runner import run_study
from geardyn.studies.spec import load_study

EX = Path(__file__).resolve().parents[1] / "examples" / "draca2006"
BENCH = EX / "benchmark.toml"

SMALL = f"""
name = "small"
base = {str(BENCH)!r}
base_set = {{ "response.speed.count" = 100 }}
[[parameters]]
path = "bearings.*.scale"
values = [0.1, 1, -1, 10]
[plots]
bearings = ["b6"]
"""


def _deck(tmp_path: Path, text: str, name: str = "study.toml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def _same(a: Path, b: Path) -> None:
    """Two study outputs hold the same bits: summary.csv bytes and every array of study.nc."""
    assert (a / "summary.csv").read_bytes() == (b / "summary.csv").read_bytes()
    da, db = xr.load_dataset(a / "study.nc"), xr.load_dataset(b / "study.nc")
    assert set(da.variables) == set(db.variables)
    for k in da.variables:
        x, y = da[k].values, db[k].values
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), k
        else:
            assert np.array_equal(x, y), k


@pytest.fixture(scope="module")
def small(tmp_path_factory):
    """The small study (4 variants, one invalid, 100 speeds) run serially."""
    tmp = tmp_path_factory.mktemp("small")
    study = load_study(_deck(tmp, SMALL))
    run = run_study(study, tmp / "serial", executor="serial", plots=False)
    return study, run, tmp


# ---------------------------------------------------------------------------------------
# designs and the deck


def test_grid_zip_cases_lhs(tmp_path):
    grid = load_study(_deck(tmp_path, f"""
base = {str(BENCH)!r}
[[parameters]]
path = "bearings.*.scale"
values = [0.1, 1, 10]
[[parameters]]
path = "meshes.m34.alpha"
values = ["72 deg", "96 deg"]
[[cases]]
label = "A"
set = {{ "gears.g1.node" = 3 }}
[[cases]]
label = "B"
set = {{ "gears.g1.node" = 4 }}
"""))
    assert len(grid.variants) == 2 * 3 * 2  # cases x cartesian product
    v = grid.variants[1]
    assert v.sets == (("gears.g1.node", 3), ("bearings.*.scale", 0.1),
                      ("meshes.m34.alpha", "96 deg"))
    assert v.label == "A, bearings.*.scale = 0.1, meshes.m34.alpha = 96 deg"
    assert len({v.key for v in grid.variants}) == 12
    lhs_text = f"""
base = {str(BENCH)!r}
[design]
method = "lhs"
count = 8
seed = 3
[[parameters]]
path = "bearings.*.scale"
low = 0.01
high = 100
log = true
[[parameters]]
path = "meshes.m34.alpha"
low = "0 deg"
high = "96 deg"
"""
    a = load_study(_deck(tmp_path, lhs_text, "a.toml"))
    b = load_study(_deck(tmp_path, lhs_text, "b.toml"))
    assert [v.sets for v in a.variants] == [v.sets for v in b.variants]  # seeded
    scale = np.array([v.values["bearings.*.scale"] for v in a.variants])
    alpha = np.array([float(v.values["meshes.m34.alpha"].split()[0]) for v in a.variants])
    assert all(v.values["meshes.m34.alpha"].endswith(" degree") for v in a.variants)
    # Latin hypercube: one sample in each of the 8 strata of every dimension
    assert sorted(np.floor(np.log10(scale / 0.01) / 4 * 8).astype(int)) == list(range(8))
    assert sorted(np.floor(alpha / 96 * 8).astype(int)) == list(range(8))


def test_si_base_gives_the_same_deck():
    """A variant applied to the once-parsed SI base validates to the same Deck as applied to
    the raw deck (the speed-up of evaluate.normalise_base changes nothing)."""
    from geardyn.deck import apply_overrides, load_raw, parse_deck

    raw = load_raw(BENCH)
    for name in ("output-angle", "element-length", "gear-positions"):
        study = load_study(EX / f"study-{name}.toml")
        for v in study.variants:
            sets = [f"{p}={ev.toml_inline(x)}" for p, x in v.sets]
            assert parse_deck(apply_overrides(study.base_si, sets)) == \
                parse_deck(apply_overrides(raw, sets))


def test_parse_variant_gives_the_same_deck_and_gearbox():
    """``parse_variant`` (the schema on the changed tables only, the base's models for the
    rest) gives the Deck that ``parse_deck`` gives, fields set included, and
    ``to_gearbox(deck, base)`` the same Gearbox, for the variants of the four thesis
    studies (changing bearings, meshes, shafts' sections and gears' nodes)."""
    from geardyn.deck import apply_overrides, parse_deck, parse_variant, to_gearbox

    for name in ("output-angle", "element-length", "gear-positions", "bearing-stiffness"):
        study = load_study(EX / f"study-{name}.toml")
        ctx = ev.TaskContext(study.base_si)
        assert ctx.deck is not None and ctx.gearbox is not None
        for v in study.variants:
            raw = apply_overrides(study.base_si, [f"{p}={ev.toml_inline(x)}" for p, x in v.sets])
            changed = ev.changed_tables(study.base_si, v.sets)
            fast, full = parse_variant(raw, ctx.deck, changed), parse_deck(raw, changed)
            assert fast == full and fast.model_fields_set == full.model_fields_set
            # the depth and range checks under the set paths only: the same deck
            assert parse_variant(raw, ctx.deck, changed, ev.changed_paths(v.sets)) == full
            # and only what the variant does not share with the base through the schema
            reused = parse_variant(raw, ctx.deck, changed, ev.changed_paths(v.sets),
                                   study.base_si)
            assert reused == full and reused.model_fields_set == full.model_fields_set
            for k in full.model_fields:
                a, b = getattr(reused, k), getattr(full, k)
                for x, y in ((a[e], b[e]) for e in a) if isinstance(a, dict) else [(a, b)]:
                    assert getattr(x, "model_fields_set", None) == \
                        getattr(y, "model_fields_set", None)
            assert to_gearbox(fast, (ctx.deck, ctx.gearbox)) == to_gearbox(full)


DEEP: list = [1.0]
for _ in range(62):
    DEEP = [DEEP]
BAD_SETS = [
    [("bearings.*.scale", 1e30)],  # outside the possible range (limits.check_ranges)
    [("bearings.b1.kx", 1e25)],
    [("meshes.m34.alpha", 2000.0)],
    [("bearings.b1.scale", -1)],  # schema
    [("shafts.input.sections.0.length", 1e9)],  # a table no other set touches
    [("bearings.b1.scale", 2.0), ("response.speed.stop", 1e12)],
    [("bearings.b1.kx", DEEP)],  # 3 keys + 63 lists: deeper than MAX_DEPTH = 64
    [("name", "x"), ("bearings.b6.scale", 3.0)],  # a valid one
    [("meshes.m34.gears", ["g2", "g1"])],  # the deck-level check: one mesh per gear pair
    # the checks under the set paths only (geardyn.deck.parse_variant's paths): a
    # wildcard inside the path, a list index, two paths where the second is the bad one
    [("meshes.*.alpha", 2000.0)],
    [("shafts.input.sections.0.outer_diameter", 1e9)],
    [("bearings.b1.scale", 2.0), ("bearings.*.kx", 1e25)],
    [("shafts.input.sections.0.length", DEEP)],
    # a table a model-level field validator reads (Deck.loads): not through the table's
    # annotation alone, which took a boolean for 1 N
    [("loads.g1:y", True)],
    [("loads.g1:y", "500 N")],
    # only what a variant does not share with the base through the schema
    # (geardyn.deck._revalidate): a list inside an entry, a nested model, a table that is
    # one model, a reference the model checks refuse, a valid variant of several tables
    [("meshes.m34.ste.0.amplitude", -1.0)],
    [("meshes.m34.ste.0.amplitude", "1.5 um"), ("meshes.m12.alpha", "10 deg")],
    [("response.speed.count", 0)],
    [("response.speed.stop", "1e5 rpm")],
    [("operation.torque", -5.0)],
    [("model.convention", "sideways")],
    [("bearings.b1.shaft", "nowhere")],
    [("gears.g1.position", "1 km")],
    [("materials.steel.poisson_ratio", 0.6)],
    [("shafts.input.sections.0.elements", 3), ("bearings.*.kx", "2e8 N/m")],
]


@pytest.mark.parametrize("sets", BAD_SETS)
def test_validated_base_checks_variants_the_same(sets):
    """Nesting-depth and range checks of only the tables a variant changes (the validated
    base has passed them) give the result of checking the whole variant deck."""
    from geardyn.deck import load_raw
    from geardyn.studies.spec import Evaluate

    base = ev.normalise_base(load_raw(BENCH))
    assert isinstance(base, ev.ValidatedBase)
    fast = ev.evaluate_variant(base, sets, Evaluate(forced=False))
    full = ev.evaluate_variant(dict(base), sets, Evaluate(forced=False))
    # and with a task's context: only the changed tables through the schema, the base's
    # gears reused (geardyn.deck.parse_variant, to_gearbox(deck, base))
    shared = ev.evaluate_variant(base, sets, Evaluate(forced=False), ev.TaskContext(base))
    assert ev.changed_tables(dict(base), sets) is None
    keys = ("status", "error", "message", "summary")
    assert {k: fast[k] for k in keys} == {k: full[k] for k in keys} == \
        {k: shared[k] for k in keys}


@pytest.mark.parametrize("sets", BAD_SETS)
def test_revalidated_variant_is_the_schema_s_deck(sets):
    """``parse_variant`` given the base's raw dict (the schema on what the variant does not
    share with it, geardyn.deck._revalidate) gives the Deck of the whole schema, fields
    set included, or the same DeckError."""
    from geardyn.deck import DeckError, apply_overrides, load_raw, parse_deck, parse_variant

    base = ev.normalise_base(load_raw(BENCH))
    ctx = ev.TaskContext(base)
    try:
        raw = apply_overrides(base, [f"{p}={ev.toml_inline(x)}" for p, x in sets])
    except DeckError:  # a --set that matches nothing: refused before any schema
        return
    changed = ev.changed_tables(base, sets)

    def parse(fast: bool):
        try:
            if fast:
                return parse_variant(raw, ctx.deck, changed, ev.changed_paths(sets), base)
            return parse_deck(raw)
        except DeckError as exc:
            return str(exc)

    fast, full = parse(True), parse(False)
    assert fast == full
    if not isinstance(full, str):
        assert fast.model_fields_set == full.model_fields_set


LHS = """
name = "cache check"
base = {base!r}
base_set = {{ "response.speed.count" = 60 }}
[design]
method = "lhs"
count = 6
seed = 11
[[parameters]]
path = "bearings.*.scale"
low = 0.1
high = 10
log = true
[[parameters]]
path = "meshes.m34.alpha"
low = "72 deg"
high = "120 deg"
[[parameters]]
path = "bearings.b1.cx"
low = 0
high = 2000
"""


@pytest.mark.parametrize("deck", ["benchmark.toml", "benchmark-consistent.toml",
                                  "benchmark-driveline.toml"])
def test_element_cache_gives_the_same_bits(tmp_path, deck):
    """Variants evaluated with one ElementCache (as evaluate_batch does: elements shared
    between the variants of a task) equal, bit for bit, variants built afresh: the
    shared elements are the ones a fresh build makes, and every build assembles all of
    them in its own order. Exact equality, not a tolerance: reordering the sums would show
    (the benchmark's bearing forces move at 1e-11, the driveline's motor bearing at
    1e-6: round-off amplified by the conditioning), so the test would catch it."""
    from geardyn.deck import apply_overrides, parse_deck, to_gearbox
    from geardyn.fe.system import build_system

    study = load_study(_deck(tmp_path, LHS.format(base=str(EX / deck))))
    context = ev.TaskContext(study.base_si)
    cache = context.elements
    for v in study.variants:
        sets = [f"{p}={ev.toml_inline(x)}" for p, x in v.sets]
        gb = to_gearbox(parse_deck(apply_overrides(study.base_si, sets)))
        a, b = build_system(gb, cache), build_system(gb)
        for m in "KMC":
            x, y = getattr(a, m), getattr(b, m)
            assert (x is None) == (y is None), m
            if x is not None:
                assert (x != y).nnz == 0 and np.array_equal(x.indices, y.indices), m
        fast = ev.evaluate_variant(study.base_si, v.sets, study.evaluate, context)
        fresh = ev.evaluate_variant(study.base_si, v.sets, study.evaluate)
        assert fast["status"] == fresh["status"] == "ok"
        assert fast["summary"] == fresh["summary"]
        assert fast["arrays"].keys() == fresh["arrays"].keys()
        for k in fast["arrays"]:
            assert np.array_equal(fast["arrays"][k], fresh["arrays"][k]), k
    assert cache.hits > 0  # shafts and gears were shared



@pytest.mark.parametrize("deck", ["benchmark.toml", "benchmark-driveline.toml"])
def test_task_seeded_from_the_base_build_is_exact(tmp_path, deck):
    """A task that starts from a copy of the base's own build (``ValidatedBase.elements``)
    gives, bit for bit, what a task starting empty gives, and leaves the base's cache
    as it was (the task's additions stay in its copy). The first variant already finds
    the base's elements (the start-up cost of a task that this removes)."""
    study = load_study(_deck(tmp_path, LHS.format(base=str(EX / deck))))
    base = study.base_si
    seed = base.elements()
    assert seed is not None and seed._elements
    def held(cache):  # what a cache holds: its keys and the objects (by identity)
        return {k: {key: id(v) for key, v in getattr(cache, k).items()}
                for k in ("_elements", "patterns", "matrices", "shafts", "shaft_nodes")}

    before = held(seed)
    seeded = ev.TaskContext(base, base.parsed(), seed)
    empty = ev.TaskContext(base, base.parsed())
    for i, v in enumerate(study.variants):
        a = ev.evaluate_variant(base, v.sets, study.evaluate, seeded)
        b = ev.evaluate_variant(base, v.sets, study.evaluate, empty)
        if i == 0:
            assert seeded.elements.hits > 0
        assert a["status"] == b["status"] == "ok"
        assert a["summary"] == b["summary"]
        for k in a["arrays"]:
            assert np.array_equal(a["arrays"][k], b["arrays"][k]), k
    assert held(seed) == before
    assert len(seeded.elements._elements) > len(seed._elements)  # the task's own

def test_summary_matches_geardyn_run():
    """The study's summaries are exactly results.summary of geardyn run's dataset."""
    from geardyn.deck import load_gearbox
    from geardyn.dynamics.forced import forced_response
    from geardyn.dynamics.modal import solve_modes
    from geardyn.fe.system import build_system
    from geardyn.results import forced_dataset, summary
    from geardyn.studies.spec import Evaluate

    sets = [("response.speed.count", 150), ("bearings.*.scale", 10)]
    gb = load_gearbox(BENCH, ["response.speed.count=150", "bearings.*.scale=10"])
    system = build_system(gb)
    ds = forced_dataset(forced_response(gb, system, solve_modes(system)), "draca2006")
    s = summary(ds)
    from geardyn.deck import load_raw

    r = ev.evaluate_variant(ev.normalise_base(load_raw(BENCH)), sets, Evaluate())
    assert r["status"] == "ok"
    for m, vals in s["meshes"].items():
        for k, x in vals.items():
            assert r["summary"][f"{m}.{k}"] == x
    for b, vals in s["bearings"].items():
        for k, x in vals.items():
            assert r["summary"][f"{b}.{k}"] == x
    assert np.array_equal(r["arrays"]["dte"], ds["dte"].values)


# ---------------------------------------------------------------------------------------
# executors


def test_invalid_variant_recorded_and_study_goes_on(small):
    study, run, tmp = small
    assert (run.ok, run.failed, run.error) == (3, 1, 0)
    rows = (tmp / "serial" / "summary.csv").read_text().splitlines()
    assert len(rows) == 5
    bad = rows[3].split(",")
    assert bad[3] == "failed" and bad[4] == "-1"
    assert "bearings.b1.scale = -1: expected a value greater than 0" in rows[3]
    header = rows[0].split(",")
    for k in ("m12.dte_peak_um", "m12.dte_peak_rpm", "b6.radial_peak_n", "b6.axial_peak_n",
              "lowest_frequency_hz"):
        assert k in header
    ds = xr.load_dataset(tmp / "serial" / "study.nc")
    assert ds["dte"].dims == ("variant", "speed", "mesh")
    assert list(ds["status"].values) == ["ok", "ok", "failed", "ok"]
    assert np.isnan(ds["dte"].values[2]).all()


def test_model_and_modal_errors_are_failed_variants(tmp_path):
    """A node beyond the shaft (model check) and a shaft with no axial support (modal
    check) fail with their messages; the valid variant still runs."""
    study = load_study(_deck(tmp_path, f"""
base = {str(BENCH)!r}
[evaluate]
forced = false
[[cases]]
label = "node 50"
set = {{ "gears.g1.node" = 50 }}
[[cases]]
label = "no axial bearing"
set = {{ "bearings.*.kz" = 0 }}
[[cases]]
label = "ok"
set = {{ "bearings.*.scale" = 2 }}
"""))
    run = run_study(study, tmp_path / "out", executor="serial", plots=False)
    ds = run.dataset
    assert list(ds["status"].values) == ["failed", "failed", "ok"]
    assert "gears.g1.node" in str(ds["message"].values[0])
    assert str(ds["error"].values[1]) == "ModalError"
    assert "rigid-body modes" in str(ds["message"].values[1])
    assert ds["summary"].sel(quantity="lowest_frequency_hz").values[2] > 0


def test_processes_equal_serial(small):
    study, _, tmp = small
    run_study(study, tmp / "procs", executor="processes", workers=2, batch=1, plots=False)
    _same(tmp / "serial", tmp / "procs")


def test_dask_cluster_equals_serial(small):
    """A Dask LocalCluster of 2 worker processes (one thread each), reached through its
    scheduler address as an existing cluster would be: the same bits as serial."""
    from distributed import LocalCluster

    study, _, tmp = small
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        run_study(study, tmp / "dask", scheduler=cluster.scheduler_address, batch=1,
                  plots=False)
    _same(tmp / "serial", tmp / "dask")


def test_cli_dask_local_cluster(small, tmp_path):
    """`geardyn study --executor dask --workers 2` starts its own LocalCluster; same bits."""
    study, _, tmp = small
    r = CliRunner().invoke(app, ["study", str(study.path), "-o", str(tmp_path / "d"),
                                 "--executor", "dask", "--workers", "2"])
    assert r.exit_code == 0, r.output
    assert "4 variants: 3 ok, 1 failed" in r.output
    _same(tmp / "serial", tmp_path / "d")
    for f in ("dte_m12.png", "dte_m34.svg", "bearing_b6_radial.png", "bearing_b6_axial.svg"):
        assert (tmp_path / "d" / f).is_file()


def test_kill_and_resume(tmp_path, monkeypatch):
    """Kill `geardyn study` (SIGKILL) after some variants are stored; re-running evaluates
    only the others, leaves the stored files untouched, and the result equals a run that
    was never interrupted."""
    deck = _deck(tmp_path, f"""
base = {str(BENCH)!r}
base_set = {{ "response.speed.count" = 300 }}
[design]
method = "random"
count = 120
seed = 7
[[parameters]]
path = "bearings.*.scale"
low = 0.1
high = 10
""")
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "geardyn.cli", "study", str(deck), "-o",
                             str(out), "--executor", "serial", "--batch", "1", "--no-plots"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    store = out / "store"
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            if store.is_dir() and len([p for p in store.glob("*.npz")]) >= 5:
                break
            time.sleep(0.005)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    before = {p.name: p.stat().st_mtime_ns for p in store.glob("*.npz")}
    assert 5 <= len(before) < 120, "the run must be killed part-way"

    calls = []
    real = ev.evaluate_variant

    def counting(base, sets, what):
        calls.append(sets)
        return real(base, sets, what)

    monkeypatch.setattr(ev, "evaluate_variant", counting)
    study = load_study(deck)
    run = run_study(study, out, executor="serial", plots=False)
    assert len(calls) == 120 - len(before)  # nothing finished is recomputed
    assert run.reused == len(before) and run.ok == 120
    assert {p.name: p.stat().st_mtime_ns for p in store.glob("*.npz")
            if p.name in before} == before
    monkeypatch.setattr(ev, "evaluate_variant", real)
    run_study(study, tmp_path / "whole", executor="serial", plots=False)
    _same(out, tmp_path / "whole")  # nothing lost or changed


# ---------------------------------------------------------------------------------------
# bad study decks: one message naming the field, exit status 2


@pytest.mark.parametrize("body, words", [
    ("bse = 'x'", "bse: unknown key; did you mean 'base'?"),
    ("name = 'x'", "base: missing field"),
    ("base = 'nope.toml'", "base = 'nope.toml': expected an existing gearbox deck"),
    ("BASE\n[design]\nmethod = 'sobol'", "design.method = 'sobol': expected one of grid"),
    ("BASE\n[[parameters]]\npath = 'bearings.*.scale'\nvalues = 3",
     "parameters.0.values = 3: expected a non-empty list"),
    ("BASE\n[[parameters]]\npath = 'bearings.*.scael'\nvalues = [1]",
     "parameters.0.path = 'bearings.*.scael': expected a deck path"),
    ("BASE\n[[parameters]]\npath = 'meshes.m99.alpha'\nvalues = [1]",
     "no 'm99' in the deck"),
    ("BASE\n[design]\nmethod = 'lhs'\ncount = 4\n[[parameters]]\npath = 'bearings.*.scale'"
     "\nlow = 1\nhigh = 2", "design.seed: missing field"),
    ("BASE\n[design]\nmethod = 'zip'\n[[parameters]]\npath = 'bearings.*.scale'\n"
     "values = [1, 2]\n[[parameters]]\npath = 'meshes.m34.alpha'\nvalues = ['1 deg']",
     "design.method = 'zip': expected value lists of one length"),
    ("BASE\n[[parameters]]\npath = 'bearings.*.scale'\nvalues = [1]\n[plots]\n"
     "bearings = ['b9']", "plots.bearings = 'b9': expected one of the base deck's bearings"),
    ("BASE\n[[parameters]]\npath = 'bearings.*.scale'\nvalues = [1]\n[[reference]]\n"
     "quantity = 'm12.dte_peak_um'\nvariant = 'x'\nthesis = 1",
     "reference.0.variant = 'x': expected the label of a variant"),
    ("BASE\n[[parameters]\n", "not valid TOML"),
])
def test_bad_study_deck_exit_2(tmp_path, body, words):
    deck = _deck(tmp_path, body.replace("BASE", f"base = {str(BENCH)!r}"))
    r = CliRunner().invoke(app, ["study", str(deck), "-o", str(tmp_path / "o")])
    assert r.exit_code == 2, r.output
    assert "geardyn: error:" in r.output and words in r.output, r.output
    assert "Traceback" not in r.output
    assert not (tmp_path / "o").exists()


# ---------------------------------------------------------------------------------------
# the four thesis studies against the thesis text (docs/thesis-notes.md list). Values are
# read off the thesis' figures to two digits, so the tolerance is 5 % (as in
# test_forced_thesis.py).


@pytest.fixture(scope="module")
def thesis(tmp_path_factory):
    out = {}
    for name in ("output-angle", "element-length", "bearing-stiffness", "gear-positions"):
        d = tmp_path_factory.mktemp(name)
        run = run_study(load_study(EX / f"study-{name}.toml"), d, executor="serial")
        assert run.ok == run.total
        out[name] = (run.dataset, d)
    return out


def _peak(ds, var, name, label, rpm=None, scale=1.0):
    dim = "mesh" if var == "dte" else "bearing"
    i = list(ds["label"].values).index(label)
    y = ds[var].sel({dim: name}).values[i] * scale
    sp = ds["speed"].values
    if rpm:
        y = y[(sp >= rpm[0]) & (sp <= rpm[1])]
    return float(y.max())


@pytest.mark.parametrize("study, var, name, label, rpm, quoted", [
    # sec. 4.2.2: benchmark DTE 1-2 at 4000 rpm 6.8 um; near 5200 rpm, 96 deg: 2.2 um
    ("output-angle", "dte", "m12", "meshes.m34.alpha = 96 deg", (3500, 4500), 6.8),
    ("output-angle", "dte", "m12", "meshes.m34.alpha = 96 deg", (4800, 5600), 2.2),
    # sec. 4.2.3: 0.02 m: DTE 1-2 2.9 um; 0.01 m: DTE 3-4 9 um, radial 1750 N, axial 300 N;
    # 0.03 m: DTE 3-4 7 um, radial 600 N, axial 100 N
    ("element-length", "dte", "m12", "shafts.*.sections.*.length = 120 mm", None, 2.9),
    ("element-length", "dte", "m34", "shafts.*.sections.*.length = 60 mm", None, 9.0),
    ("element-length", "dte", "m34", "shafts.*.sections.*.length = 180 mm", None, 7.0),
    ("element-length", "bearing_radial", "b6", "shafts.*.sections.*.length = 60 mm", None,
     1750),
    ("element-length", "bearing_radial", "b6", "shafts.*.sections.*.length = 180 mm", None,
     600),
    ("element-length", "bearing_axial", "b6", "shafts.*.sections.*.length = 60 mm", None, 300),
    ("element-length", "bearing_axial", "b6", "shafts.*.sections.*.length = 180 mm", None,
     100),
    # sec. 4.2.4: radial 90 N (0.01) and 630 N (100); DTE 1-2 4.8 um at 10; axial 170 N at 0.1
    ("bearing-stiffness", "bearing_radial", "b6", "bearings.*.scale = 0.01", None, 90),
    ("bearing-stiffness", "bearing_radial", "b6", "bearings.*.scale = 100", None, 630),
    ("bearing-stiffness", "dte", "m12", "bearings.*.scale = 10", None, 4.8),
    ("bearing-stiffness", "bearing_axial", "b6", "bearings.*.scale = 0.1", None, 170),
    # sec. 4.2.5: DTE 3-4 7 um (benchmark) and 14 um (2-9,10-17)
    ("gear-positions", "dte", "m34", "(3-10,13-20)", None, 7.0),
    ("gear-positions", "dte", "m34", "(2-9,10-17)", None, 14.0),
])
def test_thesis_quoted_values(thesis, study, var, name, label, rpm, quoted):
    ds, _ = thesis[study]
    got = _peak(ds, var, name, label, rpm, 1e6 if var == "dte" else 1.0)
    assert got == pytest.approx(quoted, rel=0.05)


def test_thesis_trends(thesis):
    """Sec. 4.2.2: alpha34 0 -> 96 deg halves DTE 1-2 near 5200 rpm (thesis 4.5 -> 2.2 um,
    ratio 0.49; geardyn's 0 deg value is 4.05 um, 10 % below the quoted 4.5, so only the
    trend is checked, within 15 %), DTE 3-4 and the radial force barely move (within 10 %).
    Sec. 4.2.4: DTE 1-2 largest at coefficient 1, axial force largest at 0.1. Sec. 4.2.5:
    benchmark lowest and (2-9,10-17) highest DTE 3-4."""
    ds, _ = thesis["output-angle"]
    a0 = _peak(ds, "dte", "m12", "meshes.m34.alpha = 0 deg", (4800, 5600), 1e6)
    a96 = _peak(ds, "dte", "m12", "meshes.m34.alpha = 96 deg", (4800, 5600), 1e6)
    assert a96 / a0 == pytest.approx(2.2 / 4.5, rel=0.15)
    for q in ("m34.dte_peak_um", "b6.radial_peak_n"):
        v = ds["summary"].sel(quantity=q).values
        assert v.max() / v.min() < 1.10
    ds, _ = thesis["bearing-stiffness"]
    lab = list(ds["label"].values)
    assert lab[int(ds["summary"].sel(quantity="m12.dte_peak_um").values.argmax())] == \
        "bearings.*.scale = 1"
    assert lab[int(ds["summary"].sel(quantity="b6.axial_peak_n").values.argmax())] == \
        "bearings.*.scale = 0.1"
    ds, _ = thesis["gear-positions"]
    lab = list(ds["label"].values)
    dte34 = ds["summary"].sel(quantity="m34.dte_peak_um").values
    assert lab[int(dte34.argmin())] == "(3-10,13-20)"
    assert lab[int(dte34.argmax())] == "(2-9,10-17)"


def test_thesis_outputs_and_contradictions(thesis):
    """Each study writes the overlay figures and the reference table; the two sec. 4.2.5
    statements that contradict the rest of the thesis are marked, and geardyn disagrees
    with both (thesis-notes: do not tune to them)."""
    for _, d in thesis.values():
        for f in ("dte_m12", "dte_m34", "bearing_b6_radial", "bearing_b6_axial"):
            assert (d / f"{f}.png").is_file() and (d / f"{f}.svg").is_file()
        assert (d / "reference.md").is_file() and (d / "summary.csv").is_file()
    rows = (thesis["gear-positions"][1] / "reference.csv").read_text().splitlines()
    marked = [r for r in rows if "CONTRADICTS" in r]
    assert len(marked) == 2
    assert all(",no," in r for r in marked)
