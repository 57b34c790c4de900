"""report.html of a ``geardyn study`` folder from its study.nc: results against each
parameter, overlays of the curves over speed coloured by the parameter, and a sortable
table of the variants."""

from __future__ import annotations

import math
import re

import numpy as np

from .page import esc, figure, fmt, page, table

_NUM = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*)$")


def parameter_numbers(texts) -> tuple[np.ndarray | None, str]:
    """The values of a parameter column as numbers and their unit.

    Parameters
    ----------
    texts : iterable of str
        Values as the study wrote them (``'72 deg'``, ``'0.01'``).

    Returns
    -------
    (numpy.ndarray or None, str)
        The numbers and their common unit (``'deg'``, ``''`` for SI); (None, '') when some
        value is not a number (named cases, lists) or the units differ.
    """
    vals, units = [], set()
    for t in texts:
        m = _NUM.match(str(t))
        if not m:
            return None, ""
        vals.append(float(m.group(1)))
        units.add(m.group(2))
    if len(units) > 1:
        return None, ""
    return np.array(vals), (units.pop() if units else "")


_LONG = re.compile(r"[-+]?\d+\.\d{5,}(?:[eE][-+]?\d+)?")


def short_label(label: str, digits: int = 4) -> str:
    """A variant label with long floats cut to ``digits`` significant digits.

    Parameters
    ----------
    label : str
        E.g. ``'bearings.*.scale = 0.11113811371019535'``.
    digits : int
        Significant digits kept.

    Returns
    -------
    str
        E.g. ``'bearings.*.scale = 0.1111'``; short numbers are left as they are.
    """
    return _LONG.sub(lambda m: f"{float(m.group(0)):.{digits}g}", label)


QUANTITY_UNITS = (("_um", "µm"), ("_n", "N"), ("_hz", "Hz"), ("_rpm", "rpm"))


def quantity_unit(q: str) -> str:
    """The unit of a summary key from its suffix: 'm12.dte_peak_um' -> 'µm'."""
    for suffix, unit in QUANTITY_UNITS:
        if q.endswith(suffix):
            return unit
    return "1"


def _key_quantities(ds) -> list[str]:
    """The summaries plotted against the parameters (peaks, lowest frequency)."""
    qs = [str(q) for q in ds["quantity"].values]
    keep = [q for q in qs if q.endswith(("dte_peak_um", "radial_peak_n", "axial_peak_n",
                                         "mesh_force_peak_n", "lowest_frequency_hz"))]
    return keep or qs


def vs_parameter_figures(ds) -> str:
    """One figure per numeric parameter: each key summary against it (ok variants)."""
    import plotly.graph_objects as go
    from plotly.subplots import make_subplots

    ok = np.array([str(s) == "ok" for s in ds["status"].values])
    params = [str(p) for p in ds["parameter"].values]
    qs = _key_quantities(ds)
    qi = {str(q): j for j, q in enumerate(ds["quantity"].values)}
    labels = [short_label(str(x)) for x in ds["label"].values]
    out = []
    for pi, p in enumerate(params):
        x, unit = parameter_numbers(ds["parameter_value"].values[:, pi])
        categorical = x is None
        if x is None:
            x = np.array([str(v) for v in ds["parameter_value"].values[:, pi]], dtype=object)
        cols = min(3, len(qs))
        rows = math.ceil(len(qs) / cols)
        fig = make_subplots(rows=rows, cols=cols, subplot_titles=qs,
                            horizontal_spacing=0.08, vertical_spacing=0.5 / max(rows, 1))
        for j, q in enumerate(qs):
            y = ds["summary"].values[:, qi[q]]
            sel = ok & np.isfinite(y)
            xs, ys, ls = x[sel], y[sel], np.array(labels, dtype=object)[sel]
            if not categorical:
                o = np.argsort(xs, kind="stable")
                xs, ys, ls = xs[o], ys[o], ls[o]
            r, c = j // cols + 1, j % cols + 1
            fig.add_trace(go.Scatter(x=xs, y=ys, mode="lines+markers", name=q, text=ls,
                                     showlegend=False,
                                     hovertemplate="%{text}<br>" + q + " = %{y:.4g} "
                                     + quantity_unit(q) + "<extra></extra>"), row=r, col=c)
            fig.update_yaxes(title_text=quantity_unit(q), row=r, col=c)
            xt = f"{p} ({unit})" if unit else p
            fig.update_xaxes(title_text=xt, row=r, col=c)
            if not categorical and len(xs) and xs.min() > 0 and xs.max() / xs.min() > 50:
                fig.update_xaxes(type="log", row=r, col=c)
        fig.update_layout(title=f"Results against {p}", showlegend=False)
        out.append(figure(fig, f"fig-param-{pi}", height=260 * rows + 80))
    return "".join(out) or "<p class='note'>No parameters.</p>"


# curves per overlay figure: beyond it the overlay shows this many, spread evenly over the
# variants (in the order of the colour parameter), and says so; all are in study.nc. A
# 600-variant study wrote 8 overlays of 600 curves each: a 65 MB report.html, 4 s to
# write, slow to open, and no more readable than 200 curves.
MAX_OVERLAY_CURVES = 200


def overlay_figures(ds) -> str:
    """Curves over speed of every ok variant (at most ``MAX_OVERLAY_CURVES``, spread over
    the variants), coloured by the first numeric parameter (a colour bar) or told apart by
    hover labels."""
    import plotly.graph_objects as go
    from plotly.colors import sample_colorscale

    if "dte" not in ds:
        return "<p class='note'>No forced response in this study.</p>"
    ok = [i for i, s in enumerate(ds["status"].values) if str(s) == "ok"]
    params = [str(p) for p in ds["parameter"].values]
    colour_by, cvals, cunit = "", None, ""  # colour_by is read only where cvals is set
    for pi, p in enumerate(params):
        x, unit = parameter_numbers(ds["parameter_value"].values[:, pi])
        if x is not None and len(set(x.tolist())) > 1:
            colour_by, cvals, cunit = p, x, unit
            break
    labels = [short_label(str(x)) for x in ds["label"].values]
    if cvals is not None:
        logc = cvals.min() > 0 and cvals.max() / cvals.min() > 50
        c = np.log10(cvals) if logc else cvals
        t = (c - c.min()) / ((c.max() - c.min()) or 1.0)
        colours = sample_colorscale("Viridis", t.tolist())
    else:
        logc = False
        colours = [None] * len(labels)
    shown, note = ok, ""
    if len(ok) > MAX_OVERLAY_CURVES:
        # evenly over the variants in the colour parameter's order (its whole range shows)
        order = sorted(ok, key=lambda i: cvals[i]) if cvals is not None else ok
        pick = np.unique(np.linspace(0, len(order) - 1, MAX_OVERLAY_CURVES).round().astype(int))
        shown = sorted(order[j] for j in pick)
        note = f" ({len(shown)} of {len(ok)} variants; every curve is in study.nc)"
    out = []
    groups = [("dte", "mesh", 1e6, "DTE (µm)")]
    if "bearing" in ds.coords and ds.sizes.get("bearing", 0):
        groups += [("bearing_radial", "bearing", 1.0, "radial force (N)")]
    for var, dim, k, ylab in groups:
        for name in [str(v) for v in ds[dim].values]:
            # single precision (7 digits; hover shows 4) and, for evenly spaced speeds, x
            # as a start and a step: the report carries 4 bytes per point, not 16
            y = (ds[var].sel({dim: name}).values * k).astype(np.float32)
            traces = []
            for i in shown:
                xs = ds["speed_rpm"].values[i] if "speed_rpm" in ds else ds["speed"].values
                traces.append(go.Scatter(**_speed_axis(xs), y=y[i], mode="lines",
                                         name=labels[i],
                                         line=dict(color=colours[i], width=1.2),
                                         showlegend=False, hovertemplate=esc(labels[i])
                                         + ": %{y:.4g}<extra></extra>"))
            if cvals is not None:
                ct = f"{colour_by} ({cunit})" if cunit else colour_by
                cv = np.log10(cvals) if logc else cvals
                traces.append(go.Scatter(
                    x=[None], y=[None], mode="markers", showlegend=False, hoverinfo="skip",
                    marker=dict(colorscale="Viridis", cmin=float(cv.min()),
                                cmax=float(cv.max()), color=[float(cv.min())],
                                colorbar=dict(title=("log10 " if logc else "") + ct))))
            fig = go.Figure(data=traces)  # one validation of the list, not one per curve
            fig.update_layout(title=f"{ylab.split(' (')[0]} at {name}, one curve per "
                              f"variant{note}",
                              xaxis_title="input shaft speed (rpm)", yaxis_title=ylab)
            out.append(figure(fig, f"fig-overlay-{var}-{name}"))
    return "".join(out)


def _speed_axis(xs: np.ndarray) -> dict:
    """A trace's x: ``x0`` and ``dx`` where the speeds are evenly spaced (to 1e-9 of the
    largest), else the speeds in single precision.

    >>> _speed_axis(np.array([100.0, 200.0, 300.0]))
    {'x0': 100.0, 'dx': 100.0}
    >>> sorted(_speed_axis(np.array([100.0, 200.0, 400.0])))
    ['x']
    """
    xs = np.asarray(xs, dtype=float)
    if xs.size > 1 and np.all(np.isfinite(xs)):
        dx = (xs[-1] - xs[0]) / (xs.size - 1)
        even = xs[0] + dx * np.arange(xs.size)
        if np.max(np.abs(xs - even)) <= 1e-9 * np.max(np.abs(xs)):
            return {"x0": float(xs[0]), "dx": float(dx)}
    return {"x": xs.astype(np.float32)}


def variants_table(ds) -> str:
    """Sortable table: one row per variant, its parameters and summaries (with units)."""
    params = [str(p) for p in ds["parameter"].values]
    qs = [str(q) for q in ds["quantity"].values]
    rows = []
    for i in range(ds.sizes["variant"]):
        r = [i, short_label(str(ds["label"].values[i])), str(ds["status"].values[i])]
        for pi in range(len(params)):
            t = str(ds["parameter_value"].values[i, pi])
            try:
                r.append(float(t))  # a bare number sorts as one
            except ValueError:
                r.append(t)
        r += [float(v) for v in ds["summary"].values[i]]
        rows.append(r)
    heads = ["variant", "label", "status"] + params + [
        f"{q} ({quantity_unit(q)})" for q in qs]
    return ("<p class='note'>Click a column heading to sort.</p><div class='scroll'>"
            + table(heads, rows, sortable=True, table_id="variants-table") + "</div>")


def study_report_html(ds) -> str:
    """The report.html text of a study.

    Parameters
    ----------
    ds : xarray.Dataset
        The study dataset (study.nc, ``variant`` dimension).

    Returns
    -------
    str
        A complete, self-contained HTML document.
    """
    from .. import __version__

    status = [str(s) for s in ds["status"].values]
    info = [["study", ds.attrs.get("study", "")], ["base deck", ds.attrs.get("base", "")],
            ["orders combined by", ds.attrs.get("combine", "")],
            ["variants", str(len(status))],
            ["ok / failed / error", f"{status.count('ok')} / {status.count('failed')} / "
             f"{status.count('error')}"],
            ["parameters", ", ".join(str(p) for p in ds["parameter"].values)],
            ["geardyn version", ds.attrs.get("geardyn_version", __version__)]]
    sections = [("study", "Study", table(["", "value"], info, table_id="study-table")),
                ("parameters", "Results against the parameters", vs_parameter_figures(ds)),
                ("overlays", "Curves over speed", overlay_figures(ds)),
                ("variants", "Variants", variants_table(ds))]
    name = ds.attrs.get("study", "study")
    return page(f"geardyn study: {name}", f"{len(status)} variants of "
                f"{ds.attrs.get('base', '')} · {fmt(status.count('ok'))} ok", sections)
