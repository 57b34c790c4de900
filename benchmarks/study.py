"""Study throughput: variants per second for the thesis benchmark gearbox, each variant
modes plus a 500-speed forced response (both meshes, first STE harmonic), serial against
2 local worker processes (and a 2-worker Dask LocalCluster), with the speed-up.

The study is a seeded Latin hypercube over the bearing stiffness coefficient (0.1-10, log)
and the output shaft angle alpha34 (72-120 deg), N variants (default 1000). Each run goes
into a fresh temporary folder (nothing reused from a store) and is timed from the call to
the end of the last stored task, so process / cluster start-up is included; the per-stage
profile of one variant (best of repeats, one BLAS thread) says where the time goes.
Target (issue 9): at least 250 variants per second per core in the serial run.

Run: ``.venv/bin/python benchmarks/study.py [N] [--json] [--no-dask]``.
"""

from __future__ import annotations

import json
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
DECK = HERE.parent / "examples" / "draca2006" / "benchmark.toml"

STUDY = """
name = "benchmark throughput"
base = {base!r}
base_set = {{ "response.speed.count" = 500 }}
[design]
method = "lhs"
count = {n}
seed = 2006
[[parameters]]
path = "bearings.*.scale"
low = 0.1
high = 10
log = true
[[parameters]]
path = "meshes.m34.alpha"
low = "72 deg"
high = "120 deg"
"""


def stage_profile(study, repeat: int = 30) -> dict:
    """Best-of times (ms) of each stage of one variant, one BLAS thread."""
    import numpy as np
    from threadpoolctl import threadpool_limits

    from geardyn.deck import (
        apply_overrides,
        apply_values,
        load_raw,
        parse_deck,
        parse_variant,
        to_gearbox,
    )
    from geardyn.dynamics.forced import forced_response
    from geardyn.dynamics.modal import solve_modes
    from geardyn.fe.system import build_system
    from geardyn.studies.evaluate import (
        TaskBase,
        _forced,
        changed_paths,
        changed_tables,
        evaluate_variant,
        toml_inline,
    )

    v = study.variants[0]
    sets = [f"{p}={toml_inline(x)}" for p, x in v.sets]
    raw_base = load_raw(DECK)
    raw_base["response"]["speed"]["count"] = 500

    def best(fn):
        out, ts = None, []
        for _ in range(repeat):
            t = time.perf_counter()
            out = fn()
            ts.append(time.perf_counter() - t)
        return min(ts) * 1e3, out

    with threadpool_limits(limits=1):
        res = {}
        res["parse_raw_deck_ms"], _ = best(lambda: parse_deck(apply_overrides(raw_base, sets)))
        res["parse_si_deck_ms"], deck = best(lambda: parse_deck(apply_overrides(study.base_si,
                                                                                sets)))
        res["to_gearbox_ms"], gb = best(lambda: to_gearbox(deck))
        res["build_system_ms"], system = best(lambda: build_system(gb))
        res["solve_modes_ms"], modes = best(lambda: solve_modes(system))
        res["forced_response_ms"], fr = best(lambda: forced_response(gb, system, modes))
        res["summaries_ms"], _ = best(lambda: _forced(fr, "draca2006", {}, {}, {}))
        res["evaluate_variant_ms"], _ = best(lambda: evaluate_variant(study.base_si, v.sets,
                                                                      study.evaluate))
        # the same inside a task, as the runner evaluates (TaskContext: base deck parsed
        # once, shared elements and patterns)
        tb = TaskBase.of(study.base_si)
        ctx = tb.context
        raw_v = apply_values(tb, v.sets)
        changed, paths = changed_tables(tb, v.sets), changed_paths(v.sets)
        res["parse_variant_in_task_ms"], deck_v = best(
            lambda: parse_variant(raw_v, ctx.deck, changed, paths, tb))
        res["to_gearbox_in_task_ms"], gb_v = best(
            lambda: to_gearbox(deck_v, (ctx.deck, ctx.gearbox)))
        res["build_system_in_task_ms"], _ = best(lambda: build_system(gb_v, ctx.elements))
        res["evaluate_variant_in_task_ms"], _ = best(
            lambda: evaluate_variant(tb, v.sets, study.evaluate))
        res["n_dof"] = int(system.n_dof)
        res["n_speeds"] = int(np.asarray(fr.speeds).size)
    return res


def _loop(path: str, n: int) -> float:
    """Variants per second of a plain loop over the first n variants (one BLAS thread)."""
    from threadpoolctl import threadpool_limits

    from geardyn.studies.evaluate import evaluate_variant
    from geardyn.studies.spec import load_study

    st = load_study(path)
    with threadpool_limits(limits=1):
        for v in st.variants[:10]:
            evaluate_variant(st.base_si, v.sets, st.evaluate)
        t = time.perf_counter()
        for v in st.variants[:n]:
            evaluate_variant(st.base_si, v.sets, st.evaluate)
        return n / (time.perf_counter() - t)


def control(path: str, n: int) -> tuple[float, float]:
    """The machine's own scaling, without the study executors: a plain evaluation loop in
    one process, then two such loops at the same time (their rates summed)."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    one = _loop(path, n)
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        two = sum(pool.map(_loop, [path, path], [n, n]))
    return one, two


def timed_run(study, executor: str, workers: int | None) -> dict:
    from geardyn.studies.runner import run_study

    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        run = run_study(study, tmp, executor=executor, workers=workers, plots=False)
        wall = time.perf_counter() - t
    assert run.ok == run.total, run.failures[:3]
    return {"executor": executor, "workers": workers or 1, "variants": run.evaluated,
            "evaluate_s": run.seconds, "wall_s": wall,
            "variants_per_s": run.evaluated / run.seconds, "first_task_s": run.first_s,
            "steady_variants_per_s": run.steady_rate}


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    n = int(args[0]) if args else 1000
    from geardyn.studies.spec import load_study

    tmp = tempfile.TemporaryDirectory()
    p = Path(tmp.name) / "study.toml"
    p.write_text(STUDY.format(base=str(DECK), n=n))
    study = load_study(p)
    import os

    print(f"load average before the runs: {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores "
          "(other users' processes share them)")
    prof = stage_profile(study)
    print(f"one variant ({prof['n_dof']} DOF, {prof['n_speeds']} speeds), best of 30, 1 BLAS "
          "thread, ms (the *_in_task lines as the runner evaluates, inside a task; the "
          "same variant again, so its elements come from the task's cache: distinct "
          "variants cost more, see the serial run):")
    for k, v in prof.items():
        if k.endswith("_ms"):
            print(f"  {k[:-3]:<18} {v:7.2f}")
    runs = [timed_run(study, "serial", None), timed_run(study, "processes", 2)]
    if "--no-dask" not in sys.argv:
        runs.append(timed_run(study, "dask", 2))
    base = runs[0]["variants_per_s"]
    for r in runs:
        per_core = r["variants_per_s"] / r["workers"]
        print(f"{r['executor']:<9} {r['workers']} worker(s): {r['variants']} variants in "
              f"{r['evaluate_s']:.2f} s (run_study wall {r['wall_s']:.2f} s): "
              f"{r['variants_per_s']:.0f} variants/s, {per_core:.0f} per core, "
              f"speed-up {r['variants_per_s'] / base:.2f}x; after the first task "
              f"({r['first_task_s']:.2f} s, start-up included): "
              f"{r['steady_variants_per_s']:.0f} variants/s, speed-up "
              f"{r['steady_variants_per_s'] / runs[0]['steady_variants_per_s']:.2f}x")
    one, two = control(str(p), min(n, 300))
    print(f"control (plain loops, no executor): 1 process {one:.0f} variants/s; 2 processes at "
          f"once {two:.0f} variants/s in all ({two / one:.2f}x): the machine's own scaling")
    print("target (issue 9): 250 variants/s per core in the serial run")
    tmp.cleanup()
    if "--json" in sys.argv:
        print(json.dumps({"profile": prof, "runs": runs, "control_one_process": one,
                          "control_two_processes": two}))


if __name__ == "__main__":
    main()
