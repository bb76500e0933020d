"""The design-review report (``eli-vib report``): its content, and a real browser.

One report with every section (a machine on mounts with excitations, a
``simulate:`` pulse, a ``seismic:`` section and limits that fail) is made
once per module; headless Chromium (Debian's ``chromium`` package) opens
it three times: a copy with a test-only script that checks the page on load
and writes a JSON verdict into the DOM (``--dump-dom``), a screenshot, and
print to PDF. Without Chromium the browser tests are skipped, except on CI
(env ``CI`` set), where ``.ci/run`` installs it and they must run.
"""

from __future__ import annotations

import hashlib
import html
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from eli_vib import api
from eli_vib.report.html import NO_PICTURE, scoped_svg

ROOT = Path(__file__).resolve().parent.parent
CONFIGS = ROOT / "configs"
NAME = "Machine <b>&amp; mounts</b> & co"  # markup and ampersands, escaped

EXTRA = """
excitations:
  - {kind: force, direction: z, amplitude: 500, phase: 0, point: motor_bearing}
simulate:
  pulse: {shape: half-sine, force: Fz, amplitude: 500, duration: 0.05, at: motor_bearing}
  duration: 1
seismic:
  spectrum: {code: EC8, ag: 0.2g, ground: B}
limits:
  frequency_hz: {min: 3.0, max: 12.0}
  response:
    - point: motor_bearing
      ground: {curve: VC-A}
      criterion: VC-A
"""
SECTIONS = [
    "inputs", "model", "modes", "statics", "response", "checks", "seismic",
    "simulate", "warnings",
]  # fmt: skip


def full_platform(folder: Path) -> Path:
    """configs/machine-on-mounts.yaml with every optional section and a bad name."""
    text = (CONFIGS / "machine-on-mounts.yaml").read_text(encoding="utf-8")
    text = text.replace("name: Machine on inclined mounts", f"name: '{NAME}'")
    assert NAME in text
    path = folder / "full.yaml"
    path.write_text(text + EXTRA, encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def made(tmp_path_factory):
    """(the platform file, the ReportRun, its HTML, the warnings given)."""
    pytest.importorskip("matplotlib")
    folder = tmp_path_factory.mktemp("report")
    path = full_platform(folder)
    notes: list[str] = []
    run = api.report(path, note=notes.append)
    return path, run, run.to_html(), notes


def test_sections_in_order_with_a_table_of_contents(made):
    _, _, text, _ = made
    ids = re.findall(r'<section id="([^"]+)">', text)
    assert ids == SECTIONS
    toc = re.findall(r'<li><a href="#([^"]+)">', text)
    assert toc == SECTIONS  # every section listed, each link to its anchor


def test_the_verdict_is_the_checks(made):
    _, run, text, _ = made
    assert not run.passed and run.error is None
    assert run.verdict == api.check(made[0], note=lambda _: None).verdict
    assert f"FAIL: {run.verdict}" in text
    # every check of the JSON has its row, with its detail (escaped)
    checks = json.loads(run.check.to_json())["checks"]
    for c in checks:
        assert html.escape(c["detail"], quote=True) in text
    # under the verdict, why: each failing check (the platform fails a few)
    why = text.split('<ul class="summary">', 1)[1].split("</ul>", 1)[0]
    failing = [c for c in checks if not c["passed"]]
    assert 0 < len(failing) == why.count("<li>")
    for c in failing:
        assert html.escape(f"{c['name']}: {c['detail']}", quote=True) in why


def test_the_inputs_carry_their_sha256_and_the_yaml_with_line_numbers(made):
    path, _, text, _ = made
    digest = hashlib.sha256(path.read_bytes()).hexdigest()  # independent
    assert digest in text
    lines = path.read_text(encoding="utf-8").splitlines()
    # the last line of the file, numbered
    last = f'<span class="ln">{len(lines)}  </span>{html.escape(lines[-1])}'
    assert last in text


def test_modal_table_has_the_json_frequencies(made):
    path, _, text, _ = made
    modes = json.loads(api.modal(path, note=lambda _: None).to_json())["modes"]
    for m in modes:  # the table shows 5 significant digits
        assert f">{m['frequency_hz']:.5g}<" in text


def test_failing_response_limit_has_its_band_table(made):
    _, run, text, _ = made
    checks = json.loads(run.check.to_json())["checks"]
    failing = [c for c in checks if c.get("bands") and not c["passed"]]
    assert failing, "the test platform must fail a response limit"
    for c in failing:
        head = f"<h3>Bands of {html.escape(c['name'], quote=True)}</h3>"
        assert head in text
        # the governing band (largest ratio) is the row marked governing, its
        # response in µm/s the JSON's m/s times 1e6 (4 significant digits)
        worst = max(c["bands"], key=lambda b: float(b["ratio"]))
        table = text.split(head, 1)[1].split("</table>", 1)[0]
        row = re.search(r'<tr class="governing">(.*?)</tr>', table).group(1)
        cells = re.findall(r"<td[^>]*>(.*?)</td>", row)
        assert float(cells[0]) == pytest.approx(worst["centre_hz"], rel=1e-3)
        assert float(cells[2]) == pytest.approx(1e6 * worst["response"], rel=1e-3)


def test_every_picture_is_inline_svg_with_ids_unique_in_the_page(made):
    _, _, text, _ = made
    # model, modes, sweep (dof, points), checks, seismic, simulate
    assert text.count("<svg") == 7
    ids = re.findall(r'\bid="([^"]+)"', text)
    assert len(ids) == len(set(ids))
    for ref in set(re.findall(r'(?:href="#|url\(#)([^")]+)', text)):
        assert ref in ids, ref


def test_scoped_svg_renames_ids_and_their_references():
    svg = (
        '<svg><defs><path id="a"/></defs><use xlink:href="#a"/><g clip-path="url(#a)"/>'
        '<g id="mode 1"/><g id="curve"/><g id="curve"/></svg>'
    )
    out = scoped_svg(svg, "fig-x")
    assert out == (
        '<svg><defs><path id="fig-x-a"/></defs><use xlink:href="#fig-x-a"/>'
        '<g clip-path="url(#fig-x-a)"/><g id="fig-x-mode_1"/><g id="fig-x-curve"/>'
        '<g id="fig-x-curve-2"/></svg>'
    )


def test_nothing_is_fetched_no_script_no_external_style(made):
    _, _, text, _ = made
    assert not re.search(r"""(?:src|href)\s*=\s*["']?\s*(?:https?:)?//""", text, re.I)
    assert not re.search(r"""url\(\s*["']?\s*(?:https?:)?//""", text, re.I)
    assert "<script" not in text and "<link" not in text and "@import" not in text


def test_the_platform_name_is_escaped_everywhere(made):
    _, _, text, _ = made
    assert "<b>" not in text and "</b> &" not in text  # never raw markup
    escaped = html.escape(NAME, quote=True)
    assert f"<title>Design review: {escaped}</title>" in text
    assert f"<h1>Design review: {escaped}</h1>" in text


def test_warnings_are_given_once_and_listed(made):
    _, run, text, notes = made
    assert len(notes) == len(set(notes)) and notes == run.warnings
    for w in notes:
        assert f"<li>{html.escape(w, quote=True)}</li>" in text


def test_print_css_puts_each_section_on_a_page_and_keeps_rows_whole(made):
    _, _, text, _ = made
    css = text.split("@media print", 1)[1].split("</style>", 1)[0]
    assert "section { break-before: page; }" in css
    assert re.search(r"tr, figure[^{]*\{ break-inside: avoid; \}", css)


def test_without_matplotlib_each_picture_is_a_line(tmp_path, monkeypatch):
    for name in [
        m for m in sys.modules if m == "matplotlib" or m.startswith("matplotlib.")
    ]:
        monkeypatch.setitem(sys.modules, name, None)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    path = full_platform(tmp_path)
    run = api.report(path, note=lambda _: None)
    text = run.to_html()
    assert "<svg" not in text
    # the same seven pictures, each replaced by the line
    assert text.count(html.escape(NO_PICTURE, quote=True)) == 7
    assert re.findall(r'<section id="([^"]+)">', text) == SECTIONS


def test_no_limits_is_said_and_passes(tmp_path):
    run = api.report(CONFIGS / "machine-on-mounts.yaml", note=lambda _: None)
    assert run.check is None and run.passed and run.verdict == "no limits checked"
    run.modal.design  # noqa: B018 (the run holds the modal analysis)


# --- the browser ---------------------------------------------------------------


def chromium() -> str | None:
    """Debian's chromium (or chromium-browser); None when absent."""
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if found is None and os.environ.get("CI"):
        pytest.fail("CI: chromium is missing (.ci/run installs it)")
    return found


CHECKS = """<script>
window.__errors = [];
console.error = (...a) => window.__errors.push(a.map(String).join(" "));
window.addEventListener("error", e => window.__errors.push(
  String(e.message || (e.target && (e.target.src || e.target.href)) || e)), true);
window.addEventListener("load", () => {
  const box = el => { const r = el.getBoundingClientRect(); return [r.width, r.height]; };
  const out = {
    errors: window.__errors,
    images: [...document.images].map(i => [i.complete, i.naturalWidth]),
    svgs: [...document.querySelectorAll("svg")]
      .filter(s => !s.parentElement.closest("svg")).map(box),
    anchors: [...document.querySelectorAll('a[href^="#"]')].map(a => [
      a.getAttribute("href"),
      document.getElementById(decodeURIComponent(a.getAttribute("href").slice(1)))
        !== null]),
    resources: performance.getEntriesByType("resource").map(e => e.name),
    sections: document.querySelectorAll("section").length,
  };
  const pre = document.createElement("pre");
  pre.id = "__verdict";
  pre.textContent = JSON.stringify(out);
  document.body.appendChild(pre);
});
</script>"""


def browse(exe: str, *args: str, url: str, cwd: Path) -> subprocess.CompletedProcess:
    """One headless Chromium run (its own profile folder, no sandbox: root in CI)."""
    base = [exe, "--headless", "--disable-gpu", "--no-sandbox", "--hide-scrollbars",
            f"--user-data-dir={cwd / 'profile'}", "--no-first-run"]  # fmt: skip
    return subprocess.run(
        [*base, *args, url], capture_output=True, text=True, timeout=180, cwd=cwd
    )


@pytest.fixture(scope="module")
def browser(made, tmp_path_factory):
    exe = chromium()
    if exe is None:
        pytest.skip("no chromium (apt-get install chromium)")
    folder = tmp_path_factory.mktemp("browser")
    page = folder / "review.html"
    page.write_text(made[2], encoding="utf-8")
    return exe, folder, page


def test_the_browser_shows_every_picture_and_anchor_without_errors(browser):
    exe, folder, page = browser
    probe = folder / "probe.html"  # the report with the checks first in <head>
    text = page.read_text(encoding="utf-8").replace("<head>", "<head>" + CHECKS, 1)
    probe.write_text(text, encoding="utf-8")
    done = browse(exe, "--dump-dom", "--virtual-time-budget=20000",
                  url=probe.as_uri(), cwd=folder)  # fmt: skip
    found = re.search(r'<pre id="__verdict">(.*?)</pre>', done.stdout, re.S)
    assert found, done.stderr[-2000:]
    got = json.loads(html.unescape(found.group(1)))
    assert got["errors"] == []
    assert got["resources"] == []  # nothing fetched
    assert got["sections"] == len(SECTIONS)
    assert len(got["svgs"]) == 7 and all(w > 0 and h > 0 for w, h in got["svgs"])
    assert all(ok and w > 0 for ok, w in got["images"])
    hrefs = [href for href, _ in got["anchors"]]
    assert {f"#{s}" for s in SECTIONS} | {"#top"} <= set(hrefs)  # contents, "top"
    assert all(ok for _, ok in got["anchors"]), got["anchors"]


def test_a_screenshot_of_the_first_page_is_not_blank(browser):
    image = pytest.importorskip("matplotlib.image")
    exe, folder, page = browser
    shot = folder / "first.png"
    done = browse(exe, f"--screenshot={shot}", "--window-size=1000,1400",
                  url=page.as_uri(), cwd=folder)  # fmt: skip
    assert shot.exists(), done.stderr[-2000:]
    pixels = image.imread(shot)[:, :, :3]
    colours = {tuple(p) for p in pixels.reshape(-1, 3)[::97]}
    assert len(colours) > 10  # text, table rules, the verdict's colour
    assert pixels.std() > 0.05  # not one colour with a few dots


def test_print_to_pdf_gives_a_page_per_section(browser):
    exe, folder, page = browser
    pdf = folder / "review.pdf"
    done = browse(exe, f"--print-to-pdf={pdf}", "--no-pdf-header-footer",
                  url=page.as_uri(), cwd=folder)  # fmt: skip
    assert pdf.exists(), done.stderr[-2000:]
    raw = pdf.read_bytes()
    assert raw.startswith(b"%PDF")
    pages = len(re.findall(rb"/Type\s*/Page\b", raw))
    # each section starts a page (break-before); long ones take several
    assert pages >= len(SECTIONS) + 1
