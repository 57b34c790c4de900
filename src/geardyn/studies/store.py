"""The study store: one file per finished task under DIR/store, keyed by variant hash.

Each file (``DIR/store/<hash>.npz``, written atomically with geardyn.results.atomic_write,
so a reader never sees half a file) holds the variants of one task: a JSON ``meta``
entry (key, status, message, summaries, names) and their arrays (float64, exact). A
variant is done once its file exists; a killed run loses only the tasks in flight. At the
end, ``assemble`` builds one xarray Dataset with a ``variant`` dimension in study order
from whatever files hold the study's keys (other keys, e.g. of an edited study, are left
alone), and ``write_summary_csv`` the one-row-per-variant table.

A store file that cannot be read back whole (truncated, garbage, bad metadata, empty:
a disk fault or a foreign file) is renamed ``<name>.npz.corrupt``, listed in
``Store.corrupt`` and its variants count as missing, so they are evaluated again.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..results import atomic_write
from .spec import Study, format_value

ARRAYS = ("natural_frequency", "rpm", "dte", "mesh_force", "bearing_radial", "bearing_axial",
          "dof_response")


class Store:
    """The folder of task files of a study output directory."""

    def __init__(self, folder: str | Path):
        self.folder = Path(folder)
        self.corrupt: list[Path] = []  # files found unreadable (renamed *.npz.corrupt)

    def files(self) -> list[Path]:
        if not self.folder.is_dir():
            return []
        return sorted(p for p in self.folder.glob("*.npz") if not p.name.startswith("."))

    def _read(self, f: Path) -> list[tuple[dict, dict]] | None:
        """[(meta, arrays)] of every variant in file ``f``, or None (and the file set aside
        as corrupt) if any part of it cannot be read or does not fit its metadata."""
        try:
            with np.load(f, allow_pickle=False) as z:
                m = z["meta"]  # UTF-8 bytes (uint8); a string in stores written before
                meta = json.loads(m.tobytes() if m.dtype == np.uint8 else str(m[()]))
                if not isinstance(meta, list) or not meta:
                    raise ValueError("metadata: expected a non-empty list")
                data = np.asarray(z["data"], dtype=float) if "data" in z.files else None
                out = []
                for i, m in enumerate(meta):
                    if not (isinstance(m, dict) and isinstance(m.get("key"), str)
                            and m.get("status") in ("ok", "failed", "error")
                            and isinstance(m.get("summary"), dict)
                            and isinstance(m.get("names"), dict)
                            and isinstance(m.get("arrays"), list)):
                        raise ValueError("metadata: bad entry")
                    if data is None:  # a store written before the flat layout
                        arrays = {a: np.asarray(z[f"{i}.{a}"]) for a in m["arrays"]}
                    else:
                        arrays = {a: _slice(data, m["layout"][a]) for a in m["arrays"]}
                    out.append((m, arrays))
                return out
        except Exception:  # BadZipFile, EOFError, KeyError, ValueError, OSError, ...
            self._set_aside(f)
            return None

    def _set_aside(self, f: Path) -> None:
        self.corrupt.append(f)
        try:
            f.replace(f.with_name(f.name + ".corrupt"))
        except OSError:
            pass

    def index(self) -> dict[str, Path]:
        """{variant key: file} of every stored variant (corrupt files skipped)."""
        out = {}
        for f in self.files():
            for m, _ in self._read(f) or []:
                out[m["key"]] = f
        return out

    def write(self, results: list[tuple[str, dict]]) -> Path:
        """Store the results of one task atomically; returns the file.

        Layout: ``meta`` (JSON as UTF-8 bytes: per variant its key, status, summaries,
        names, and the ``layout`` of each array as [offset, shape]) and ``data``, every
        array of the task
        flattened into one float64 vector (one zip entry instead of one per array: the
        write took 0.3 ms per variant of the benchmark study as ~200 entries)."""
        meta, chunks, offset = [], [], 0
        for key, r in results:
            layout = {}
            for name, a in r["arrays"].items():
                a = np.asarray(a, dtype=float)
                layout[name] = [offset, list(a.shape)]
                chunks.append(a.ravel())
                offset += a.size
            meta.append({"key": key, "status": r["status"], "error": r["error"],
                         "message": r["message"], "summary": r["summary"], "names": r["names"],
                         "arrays": sorted(r["arrays"]), "layout": layout})
        data = np.concatenate(chunks) if chunks else np.zeros(0)
        text = np.frombuffer(json.dumps(meta, separators=(",", ":")).encode(), np.uint8)
        name = hashlib.sha256(" ".join(k for k, _ in results).encode()).hexdigest()[:20]

        def write(tmp: Path) -> None:
            with open(tmp, "wb") as fh:
                np.savez(fh, meta=text, data=data)

        return atomic_write(self.folder / f"{name}.npz", write)

    def load(self, keys: set[str]) -> dict[str, dict]:
        """The stored results of ``keys`` (those found)."""
        out: dict[str, dict] = {}
        for f in self.files():
            for m, arrays in self._read(f) or []:
                if m["key"] in keys and m["key"] not in out:
                    r = dict(m)
                    r["arrays"] = arrays
                    out[m["key"]] = r
        return out


def _slice(data: np.ndarray, where) -> np.ndarray:
    """The array stored at ``where`` = [offset, shape] of a task's flat ``data``."""
    offset, shape = int(where[0]), tuple(int(n) for n in where[1])
    size = math.prod(shape)
    if offset < 0 or offset + size > data.size:
        raise ValueError("layout: outside the data")
    return data[offset:offset + size].reshape(shape)


def _union(lists) -> list[str]:
    out: dict[str, None] = {}
    for names in lists:
        out.update(dict.fromkeys(names))
    return list(out)


def assemble(study: Study, results: dict[str, dict]):
    """One xarray Dataset over ``variant`` (study order) of the stored ``results``.

    Coordinates: variant (0-based), variant_id (hash), label, status, error, message,
    parameter (deck paths) with parameter_value (variant, parameter) as written;
    quantity (summary keys) with ``summary`` (variant, quantity). Curves over input speed
    (rpm; a ``speed_rpm`` variable instead of a coordinate when variants differ in their
    speeds): dte (m), mesh_force (N) over mesh, bearing_radial and bearing_axial (N) over
    bearing, dof_response over dof; natural_frequency (Hz) over mode. Missing values NaN.
    """
    import xarray as xr

    vs = study.variants
    rs = [results.get(v.key) for v in vs]
    ok = [r for r in rs if r is not None and r["status"] == "ok"]
    n = len(vs)
    paths = study.paths
    quantities = _union(r["summary"] for r in ok)
    meshes = _union(r["names"].get("mesh", []) for r in ok)
    bearings = _union(r["names"].get("bearing", []) for r in ok)
    dofs = _union(r["names"].get("dof", []) for r in ok)

    def text(f):
        return np.array([f(v, r) for v, r in zip(vs, rs, strict=True)], dtype=object)

    coords: dict[str, tuple[Any, ...]] = {
        "variant": ("variant", np.arange(n)),
        "variant_id": ("variant", text(lambda v, _r: v.key)),
        "label": ("variant", text(lambda v, _r: v.label)),
        "status": ("variant", text(lambda _v, r: r["status"] if r else "missing")),
        "error": ("variant", text(lambda _v, r: r["error"] if r else "")),
        "message": ("variant", text(lambda _v, r: r["message"] if r else "")),
        "parameter": ("parameter", np.array(paths, dtype=object)),
        "quantity": ("quantity", np.array(quantities, dtype=object)),
    }
    pv = np.array([[format_value(v.values[p]) if p in v.values else "" for p in paths]
                   for v in vs], dtype=object).reshape(n, len(paths))
    summ = np.full((n, len(quantities)), np.nan)
    for i, r in enumerate(rs):
        if r is not None:
            for j, q in enumerate(quantities):
                summ[i, j] = r["summary"].get(q, np.nan)
    data: dict[str, tuple[Any, ...]] = {"parameter_value": (("variant", "parameter"), pv),
            "summary": (("variant", "quantity"), summ,
                        {"long_name": "scalar summaries (keys of geardyn run's summary.json)"})}
    n_modes = max((len(r["arrays"].get("natural_frequency", [])) for r in ok), default=0)
    if n_modes:
        f = np.full((n, n_modes), np.nan)
        for i, r in enumerate(rs):
            if r is not None and "natural_frequency" in r["arrays"]:
                a = r["arrays"]["natural_frequency"]
                f[i, : len(a)] = a
        coords["mode"] = ("mode", np.arange(1, n_modes + 1))
        data["natural_frequency"] = (("variant", "mode"), f, {"units": "Hz"})
    forced = [r for r in ok if "rpm" in r["arrays"]]
    if forced:
        grids = [r["arrays"]["rpm"] for r in forced]
        n_sp = max(len(g) for g in grids)
        same = all(len(g) == n_sp and np.array_equal(g, grids[0]) for g in grids)
        if same:
            coords["speed"] = ("speed", grids[0], {"units": "rpm",
                                                   "long_name": "input shaft speed"})
        else:
            sp = np.full((n, n_sp), np.nan)
            for i, r in enumerate(rs):
                if r is not None and "rpm" in r["arrays"]:
                    sp[i, : len(r["arrays"]["rpm"])] = r["arrays"]["rpm"]
            data["speed_rpm"] = (("variant", "speed"), sp, {"units": "rpm"})
        coords["mesh"] = ("mesh", np.array(meshes, dtype=object))
        coords["bearing"] = ("bearing", np.array(bearings, dtype=object))
        combine = study.base_si.get("response", {}).get("combine", "peak")
        groups = [("dte", "mesh", meshes, "m", "dynamic transmission error"),
                  ("mesh_force", "mesh", meshes, "N", "dynamic mesh force"),
                  ("bearing_radial", "bearing", bearings, "N", "radial bearing force"),
                  ("bearing_axial", "bearing", bearings, "N", "axial bearing force")]
        if dofs:
            coords["dof"] = ("dof", np.array(dofs, dtype=object))
            from ..results import _dof_units, _units_of

            coords["dof_units"] = ("dof", np.array(_dof_units(dofs), dtype=object))
            groups.append(("dof_response", "dof", dofs, _units_of(_dof_units(dofs)),
                           "named DOF response"))
        for var, dim, names, units, long in groups:
            a = np.full((n, n_sp, len(names)), np.nan)
            for i, r in enumerate(rs):
                if r is None or var not in r["arrays"]:
                    continue
                own = r["names"][dim]
                y = r["arrays"][var]
                for j, nm in enumerate(own):
                    a[i, : y.shape[0], names.index(nm)] = y[:, j]
            data[var] = (("variant", "speed", dim), a,
                         {"units": units, "long_name": f"{long} ({combine})"})
    ds = xr.Dataset(data, coords=coords)
    for name, (units, long) in _DESCRIPTIONS.items():
        if name in ds.variables:
            ds[name].attrs.setdefault("units", units)
            ds[name].attrs.setdefault("long_name", long)
    from .. import __version__

    ds.attrs.update(study=study.name, base=str(study.base_path.name),
                    geardyn_version=__version__,
                    combine=str(study.base_si.get("response", {}).get("combine", "")),
                    created_by="geardyn study")
    return ds


_DESCRIPTIONS = {  # units and long_name of study.nc's variables and coordinates
    "variant": ("1", "variant number (study deck order)"),
    "variant_id": ("1", "variant key in the store (hash of base deck, sets, evaluate)"),
    "label": ("1", "variant label"), "status": ("1", "ok, failed (invalid) or error"),
    "error": ("1", "exception type of a failed variant"),
    "message": ("1", "message of a failed variant"),
    "parameter": ("1", "varied deck path"), "quantity": ("1", "summary key"),
    "parameter_value": ("1", "parameter value as written in the study deck"),
    "summary": ("see quantity suffix: _um, _n, _hz, _rpm", "scalar summaries"),
    "mode": ("1", "mode number"), "natural_frequency": ("Hz", "natural frequency"),
    "speed": ("rpm", "input shaft speed"), "speed_rpm": ("rpm", "input shaft speed"),
    "mesh": ("1", "mesh"), "bearing": ("1", "bearing"), "dof": ("1", "named DOF"),
    "dof_units": ("1", "unit of each DOF"),
}


def _cell(x) -> str:
    if isinstance(x, float | np.floating):
        return "" if math.isnan(x) else repr(float(x))
    return str(x)


def write_summary_csv(ds, path: str | Path) -> Path:
    """One row per variant: variant, id, label, status, parameter values, summaries,
    error and message (floats by repr, so the file is exact and reproducible)."""
    params = [str(p) for p in ds["parameter"].values]
    quantities = [str(q) for q in ds["quantity"].values]
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["variant", "id", "label", "status", *params, *quantities, "error", "message"])
    pv, sm = ds["parameter_value"].values, ds["summary"].values
    for i in range(ds.sizes["variant"]):
        w.writerow([i, ds["variant_id"].values[i], ds["label"].values[i],
                    ds["status"].values[i], *pv[i], *(_cell(x) for x in sm[i]),
                    ds["error"].values[i], ds["message"].values[i]])
    return atomic_write(path, lambda tmp: tmp.write_text(buf.getvalue(), encoding="utf-8"))
