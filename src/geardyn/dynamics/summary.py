"""Combined curves over speed and their peaks: the one summary of a forced response.

``geardyn run`` (summary.json, through ``geardyn.results.summary``), the Python API and
studies (summary.csv) all call these, so their numbers are the same by construction.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field

import numpy as np

from ..fe.elements import OutputKey


@dataclass(frozen=True)
class Curves:
    """Combined (over all excitations) magnitudes against input speed, SI units:
    ``dte``, ``loa`` (m) and ``mesh_force`` (N) per mesh; ``bearing_radial`` and
    ``bearing_axial`` (N) per bearing; ``dof_response`` (m or rad) per named DOF;
    ``coupling_torque`` (N m) and ``coupling_radial`` (N) per shaft coupling (empty
    when the model has none)."""

    rpm: np.ndarray
    combine: str
    meshes: list[str]
    bearings: list[str]
    dofs: list[str]
    dte: np.ndarray  # (speed, mesh)
    loa: np.ndarray
    mesh_force: np.ndarray
    bearing_radial: np.ndarray  # (speed, bearing)
    bearing_axial: np.ndarray
    dof_response: np.ndarray | None  # (speed, dof)
    couplings: list[str] = field(default_factory=list)
    coupling_torque: np.ndarray | None = None  # (speed, coupling)
    coupling_radial: np.ndarray | None = None


@functools.lru_cache(maxsize=64)
def _curve_groups(keys: tuple[OutputKey, ...]) -> tuple[tuple[list[str], ...],
                                                        list[list[str]], list[int]]:
    """For a forced response's output keys: the meshes, bearings, DOFs and couplings with
    outputs (in order), the output names of every curve (one name, or the x and y of a
    radial force) and where each kind's curves end. A pure function of the keys (the same
    for every variant of a study)."""

    def elements(kind: str) -> list[str]:
        return list(dict.fromkeys(k.element for k in keys if k.kind == kind))

    meshes, bearings, dofs = elements("mesh_force"), elements("bearing"), elements("dof")
    couplings = elements("coupling")
    tables = [[[f"dte:{m}"] for m in meshes], [[f"loa:{m}"] for m in meshes],
              [[f"mesh_force:{m}"] for m in meshes],
              [[f"bearing:{b}:x", f"bearing:{b}:y"] for b in bearings],
              [[f"bearing:{b}:z"] for b in bearings], [[f"dof:{d}"] for d in dofs],
              [[f"coupling:{c}:theta_z"] for c in couplings],
              [[f"coupling:{c}:x", f"coupling:{c}:y"] for c in couplings]]
    ends = np.cumsum([0] + [len(t) for t in tables]).tolist()
    return (meshes, bearings, dofs, couplings), [g for t in tables for g in t], ends


def combined_curves(fr, combine: str) -> Curves:
    """The combined curves of a ``ForcedResponse`` (``combine``: "peak", "orders" or
    "draca2006"); the radial bearing force combines x and y as one vector."""
    (meshes, bearings, dofs, couplings), groups, ends = _curve_groups(tuple(fr.keys))
    # one call for every curve: the excitation sum of "draca2006" is then taken once
    every = fr.combined_groups(groups, combine) if groups else np.zeros((len(fr.rpm), 0))
    dte, loa, force, radial, axial, dof, torque, c_radial = (
        np.ascontiguousarray(every[:, a:b]) for a, b in zip(ends[:-1], ends[1:], strict=True))
    return Curves(np.asarray(fr.rpm, dtype=float), combine, list(meshes), list(bearings),
                  list(dofs), dte, loa, force, radial, axial, dof if dofs else None,
                  list(couplings), torque if couplings else None,
                  c_radial if couplings else None)


def peak_summary(rpm: np.ndarray, meshes: list[str], bearings: list[str], dte: np.ndarray,
                 mesh_force: np.ndarray, radial: np.ndarray, axial: np.ndarray,
                 combine: str | None = None, couplings: list[str] | None = None,
                 coupling_torque: np.ndarray | None = None,
                 coupling_radial: np.ndarray | None = None) -> dict:
    """Peaks over speed (the summary.json dict): per mesh ``dte_peak_um``,
    ``dte_peak_rpm``, ``mesh_force_peak_n``, ``mesh_force_peak_rpm``; per bearing
    ``radial_peak_n``, ``radial_peak_rpm``, ``axial_peak_n``, ``axial_peak_rpm``; per
    shaft coupling (only when there are couplings) ``torque_peak_n_m``,
    ``torque_peak_rpm``, ``radial_peak_n``, ``radial_peak_rpm``; ``speed_range_rpm``;
    and ``peaks_at_range_edge``: the peaks at the first or last speed, which are not
    resonances seen whole (widen the range).

    >>> d = peak_summary(np.array([100.0, 200.0, 300.0]), ["m"], [],
    ...                  np.array([[1e-6], [3e-6], [2e-6]]), np.ones((3, 1)),
    ...                  np.zeros((3, 0)), np.zeros((3, 0)))
    >>> d["meshes"]["m"]["dte_peak_um"], d["meshes"]["m"]["dte_peak_rpm"]
    (3.0, 200.0)
    >>> d["peaks_at_range_edge"]
    ['meshes.m.mesh_force_peak']
    """
    edge: list[str] = []
    last = len(rpm) - 1
    rpm_list = np.asarray(rpm, dtype=float).tolist()

    def peaks(y: np.ndarray) -> list[tuple[int, float]]:
        """(index, value) of each column's first maximum over speed."""
        if y.shape[1] == 0:
            return []
        i = np.argmax(y, axis=0)
        return list(zip(i.tolist(), y[i, np.arange(y.shape[1])].tolist(), strict=True))

    def peak(p: tuple[int, float], key: str) -> tuple[float, float]:
        i, v = p
        if last > 1 and i in (0, last):
            edge.append(key)
        return v, rpm_list[i]

    out: dict = {"combine": combine, "meshes": {}, "bearings": {}}
    for m, pd, pf in zip(meshes, peaks(dte), peaks(mesh_force), strict=True):
        v, s = peak(pd, f"meshes.{m}.dte_peak")
        f, fs = peak(pf, f"meshes.{m}.mesh_force_peak")
        out["meshes"][str(m)] = {"dte_peak_um": v * 1e6, "dte_peak_rpm": s,
                                 "mesh_force_peak_n": f, "mesh_force_peak_rpm": fs}
    for b, pr, pa in zip(bearings, peaks(radial), peaks(axial), strict=True):
        r, rs = peak(pr, f"bearings.{b}.radial_peak")
        a, as_ = peak(pa, f"bearings.{b}.axial_peak")
        out["bearings"][str(b)] = {"radial_peak_n": r, "radial_peak_rpm": rs,
                                   "axial_peak_n": a, "axial_peak_rpm": as_}
    if couplings:
        assert coupling_torque is not None and coupling_radial is not None
        out["couplings"] = {}
        for c, pt, pr in zip(couplings, peaks(coupling_torque), peaks(coupling_radial),
                             strict=True):
            t, ts = peak(pt, f"couplings.{c}.torque_peak")
            r, rs = peak(pr, f"couplings.{c}.radial_peak")
            out["couplings"][str(c)] = {"torque_peak_n_m": t, "torque_peak_rpm": ts,
                                        "radial_peak_n": r, "radial_peak_rpm": rs}
    out["speed_range_rpm"] = [float(rpm[0]), float(rpm[-1])]
    out["peaks_at_range_edge"] = edge
    return out


def curves_summary(c: Curves) -> dict:
    """``peak_summary`` of combined curves."""
    return peak_summary(c.rpm, c.meshes, c.bearings, c.dte, c.mesh_force, c.bearing_radial,
                        c.bearing_axial, c.combine, c.couplings, c.coupling_torque,
                        c.coupling_radial)


def flat(summary: dict) -> dict[str, float]:
    """The per-mesh, per-bearing and per-coupling peaks as flat columns
    ('m12.dte_peak_um', ...), the summary.csv of a study.

    >>> flat({"meshes": {"m12": {"dte_peak_um": 7.0}}, "bearings": {}})
    {'m12.dte_peak_um': 7.0}
    """
    return {f"{name}.{k}": v for group in ("meshes", "bearings", "couplings")
            for name, d in summary.get(group, {}).items() for k, v in d.items()}
