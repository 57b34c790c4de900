"""report.html in headless Chromium with the network blocked (what a colleague sees who
opens the file offline): no console errors, every figure renders (its screenshot is not
blank), the mode viewer animates (two frames differ), and the natural frequencies and DTE
peaks the page shows equal summary.json. The study report's table sorts on a click.

Needs Playwright and a Chromium binary (Debian: ``apt-get install chromium``); skipped
with a message otherwise. Marked slow (about a minute on 2 cores)."""

import io
import json
import shutil
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

pytestmark = pytest.mark.slow

CHROMIUM = next((p for p in ("/usr/bin/chromium", shutil.which("chromium") or "",
                             shutil.which("chromium-browser") or "") if p and Path(p).is_file()),
                None)
FIGURES = ["fig-dte", "fig-mesh_force", "fig-bearing_radial", "fig-bearing_axial",
           "fig-campbell", "fig-colourmap", "fig-frf", "fig-ste", "mode-viewer"]


@pytest.fixture(scope="module")
def browser():
    sync_api = pytest.importorskip("playwright.sync_api",
                                   reason="playwright not installed (pip install playwright)")
    if CHROMIUM is None:
        pytest.skip("Chromium not installed (apt-get install chromium): browser tests skipped")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=[
            "--no-sandbox", "--use-gl=swiftshader", "--enable-unsafe-swiftshader"])
        yield b
        b.close()


class Page:
    """A page opened from a file with every non-file request aborted, its console errors,
    page errors and blocked requests recorded."""

    def __init__(self, browser, path: Path):
        self.page = browser.new_page(viewport={"width": 1300, "height": 900})
        self.errors: list[str] = []
        self.blocked: list[str] = []
        self.page.on("console", lambda m: self.errors.append(m.text)
                     if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.errors.append(f"page error: {e}"))

        def route(r):
            if r.request.url.startswith("file:"):
                r.continue_()
            else:
                self.blocked.append(r.request.url)
                r.abort()

        self.page.route("**/*", route)
        self.page.goto(path.as_uri())
        self.page.wait_for_function("document.querySelectorAll('.js-plotly-plot').length > 0")
        self.page.wait_for_timeout(1500)

    def shot(self, selector: str):
        from PIL import Image

        el = self.page.locator(selector)
        el.scroll_into_view_if_needed()
        return Image.open(io.BytesIO(el.screenshot())).convert("RGB")


def _not_blank(img) -> bool:
    """More than a background: many distinct colours (anti-aliased lines and text) and at
    least 1 % of the pixels not the background colour (a 3D view of thin lines on white
    covers about 2.5 %)."""
    colours = img.getcolors(maxcolors=1 << 20) or []
    top = max(c for c, _ in colours) if colours else 0
    return len(colours) > 50 and top < 0.99 * img.width * img.height


@pytest.fixture(scope="module")
def run_page(browser, bench_run):
    """The run's report, the mode viewer paused (screenshots wait for a still page);
    test_mode_viewer_animates plays it."""
    pg = Page(browser, bench_run / "report.html")
    pg.page.click("#mode-play")
    return pg


def test_no_console_errors_offline(run_page):
    """Nothing fails to load or throws with the network blocked."""
    assert run_page.errors == []
    assert run_page.blocked == []  # nothing even tried to reach the network


@pytest.mark.parametrize("fid", FIGURES)
def test_figure_renders(run_page, fid):
    """Each figure draws something (a blank or half-initialised plot is one colour)."""
    img = run_page.shot(f"#{fid}")
    assert img.width > 300 and img.height > 200
    assert _not_blank(img), fid


def test_mode_viewer_animates(run_page):
    """Two screenshots of the mode viewer 0.4 s apart differ, and so does its phase."""
    from PIL import ImageChops

    run_page.page.click("#mode-play")
    assert run_page.page.text_content("#mode-play") == "pause"  # playing
    run_page.page.wait_for_timeout(300)
    a = run_page.shot("#mode-viewer")
    pa = run_page.page.get_attribute("#mode-viewer", "data-phase")
    run_page.page.wait_for_timeout(400)
    b = run_page.shot("#mode-viewer")
    pb = run_page.page.get_attribute("#mode-viewer", "data-phase")
    assert pa is not None and pa != pb
    assert ImageChops.difference(a, b).getbbox() is not None
    # another mode from the menu: the title follows
    run_page.page.select_option("#mode-select", "2")
    run_page.page.wait_for_timeout(300)
    title = run_page.page.locator("#mode-viewer .gtitle").text_content()
    assert title.startswith("mode 4:")
    run_page.page.click("#mode-play")


def _cells(page, table: str, col: int) -> list[tuple[float, str]]:
    return page.page.eval_on_selector_all(
        f"#{table} tbody tr",
        f"rows => rows.map(r => [parseFloat(r.cells[{col}].dataset.value), "
        f"r.cells[{col}].textContent])")


def test_numbers_equal_summary(run_page, bench_run):
    """The first natural frequencies and the DTE peaks on the page are summary.json's, to
    the digit (data-value) and as shown (4 significant digits)."""
    s = json.loads((bench_run / "summary.json").read_text())
    freqs = _cells(run_page, "modes-table", 1)
    want = s["natural_frequencies_hz"]
    assert [v for v, _ in freqs[: len(want)]] == want
    for (_, text), w in zip(freqs, want, strict=False):
        assert float(text) == pytest.approx(w, rel=5e-4, abs=1e-9)
    peaks = _cells(run_page, "dte-peaks", 1)
    rpm = _cells(run_page, "dte-peaks", 2)
    meshes = list(s["meshes"])
    assert [v for v, _ in peaks] == [s["meshes"][m]["dte_peak_um"] for m in meshes]
    assert [v for v, _ in rpm] == [s["meshes"][m]["dte_peak_rpm"] for m in meshes]
    for (_, text), m in zip(peaks, meshes, strict=True):
        assert float(text) == pytest.approx(s["meshes"][m]["dte_peak_um"], rel=5e-4)


def test_study_report_in_browser(browser, tmp_path_factory, examples_dir):
    """The study report: no errors offline, its figures render, and a click on a column
    heading sorts the variants by it."""
    from typer.testing import CliRunner

    from geardyn.cli import app

    tmp = tmp_path_factory.mktemp("study_report")
    base = (examples_dir / "benchmark.toml").as_posix()
    (tmp / "s.toml").write_text(
        f'name = "bearings"\nbase = "{base}"\nbase_set = {{ "response.speed.count" = 60 }}\n'
        '[[parameters]]\npath = "bearings.*.scale"\nvalues = [0.1, 100, 1, 10]\n')
    r = CliRunner().invoke(app, ["study", str(tmp / "s.toml"), "-o", str(tmp / "o"),
                                 "--executor", "serial", "--no-plots"])
    assert r.exit_code == 0, r.output
    pg = Page(browser, tmp / "o" / "report.html")
    assert pg.errors == [] and pg.blocked == []
    for fid in ("fig-param-0", "fig-overlay-dte-m12"):
        assert _not_blank(pg.shot(f"#{fid}")), fid
    # the overlay's curves (evenly spaced speeds given as x0 and dx) span the speed range
    fig = "document.getElementById('fig-overlay-dte-m12')"
    lo, hi = pg.page.evaluate(f"{fig}._fullLayout.xaxis.range")
    with xr.open_dataset(tmp / "o" / "study.nc") as ds:
        rpm = ds["speed"].values
    assert abs(lo - rpm[0]) < 1e-6 * rpm[-1] and abs(hi - rpm[-1]) < 1e-6 * rpm[-1], (lo, hi)
    xs = pg.page.evaluate(f"{fig}.calcdata[0].map(p => p.x)")  # the points as plotted
    assert np.allclose(xs, rpm, rtol=1e-9), (xs, rpm)
    col = 3  # variant, label, status, bearings.*.scale
    before = [v for v, _ in _cells(pg, "variants-table", col)]
    assert before == [0.1, 100, 1, 10]
    pg.page.click(f"#variants-table thead th:nth-child({col + 1})")
    assert [v for v, _ in _cells(pg, "variants-table", col)] == [0.1, 1, 10, 100]
    pg.page.click(f"#variants-table thead th:nth-child({col + 1})")
    assert [v for v, _ in _cells(pg, "variants-table", col)] == [100, 10, 1, 0.1]
