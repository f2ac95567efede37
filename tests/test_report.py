"""The report: structure, verdict styling, embedded figures, no request off the page, the peak
table per support, and the figures that a reader checks against the paper's."""

import base64
import html.parser
import os
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from mrcal.config import Study
from mrcal.io.output import read_csv, read_json
from mrcal.report import document
from mrcal.report.page import support_peak
from mrcal.report.runup_figures import figure_rotor, runup_figures

PNG = b"\x89PNG\r\n\x1a\n"


class _Page(html.parser.HTMLParser):
    """Tags and attributes of a page, the ids and the text."""

    def __init__(self):
        super().__init__()
        self.tags, self.ids, self.text = [], set(), []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        self.tags.append((tag, attrs))
        if "id" in attrs:
            self.ids.add(attrs["id"])

    def handle_data(self, data):
        self.text.append(data)


def parse(text):
    page = _Page()
    page.feed(text)
    return page


@pytest.fixture(scope="module")
def report(quick_run):
    text = (quick_run / "report.html").read_text(encoding="utf-8")
    return text, parse(text)


# --------------------------------------------------------------------------- document model


@pytest.mark.parametrize("sentence, css, symbol", [
    ("“A” **holds**: x = 1.", "verdict-holds", "✔"),
    ("“A” **does not hold**: x = 2.", "verdict-fails", "✘"),
    ("“A” **cannot be assessed**: no run-up.", "verdict-unknown", "?"),
    ("“A” **holds** but “B” **does not hold**.", "verdict-fails", "✘"),
    ("“A” **marginal**: margin +0.01.", "verdict-marginal", "≈"),
    ("no verdict here", None, ""),
])
def test_the_verdict_is_read_from_the_sentence(sentence, css, symbol):
    assert document.verdict(sentence) == (css, symbol)


def test_findings_render_with_their_class_symbol_and_link():
    blocks = [document.Heading("Findings", 2, "findings"),
              document.Finding("“A” **does not hold**.", "fig9"),
              document.Finding("“B” **holds**.")]
    page = parse(document.to_html(blocks, "t"))
    items = [a for tag, a in page.tags if tag == "li"]
    assert [a["class"] for a in items] == ["finding verdict-fails", "finding verdict-holds"]
    assert ("a", {"class": "to-figure", "href": "#fig9"}) in page.tags
    assert "✘" in "".join(page.text) and "✔" in "".join(page.text)


# --------------------------------------------------------------------------- the run's report


def _verdict_block(text):
    """The HTML from the verdict heading to the next h2."""
    start = text.index('<h2 id="verdict">')
    return text[start:text.index("<h2", start + 1)]


def verdict_block_checks(text):
    """The verdict block is the first section, names every claim with a verdict, its measure,
    bound and margin, defines the margin once, and gives the peaks of every case."""
    from mrcal.report.findings import FINDINGS
    assert text.index("<h2") == text.index('<h2 id="verdict">')      # the first section
    block = _verdict_block(text)
    for f in FINDINGS.values():
        # compared as text: the written page escapes quotes, a browser's DOM dump does not
        row = next(html_text(r) for r in block.split("<tr>") if f.claim in html_text(r))
        assert any(s in row for s in ("✔", "✘", "≈")) and f.bound.text() in row
    assert block.count("<strong>Margin</strong>") == 1
    assert "peak orbit [µm]" in block and "damper B2 at top speed [N]" in block
    assert "X1" in block and "Critical speeds" in block


def html_text(markup):
    """The text of an HTML fragment with its entities decoded."""
    import html
    return html.unescape(markup)


def test_the_verdict_block_is_the_first_section_and_names_every_claim(report):
    text, _ = report
    verdict_block_checks(text)


def test_contents_come_first_and_every_entry_has_its_target(report):
    text, page = report
    links = [a["href"] for tag, a in page.tags if tag == "a" and a.get("href", "").startswith("#")]
    assert links and all(href[1:] in page.ids for href in links)
    order = [text.index(f'id="{anchor}"') for anchor in
             ("verdict", "contents", "findings", "caveats", "figures", "files", "configuration")]
    assert order == sorted(order)
    # the paper's figures in the paper's order
    figures = [a for a in ("fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig10", "fig11",
                           "fig12", "fig13", "fig14", "fig15", "fig16", "fig17", "fig18")]
    assert all(f in page.ids for f in figures)
    positions = [text.index(f'id="{f}"') for f in figures]
    assert positions == sorted(positions)


def test_configuration_is_collapsed_at_the_end(report):
    text, _ = report
    details = text.rindex("<details>")
    assert text.index('id="configuration"') < details
    assert "All " in text[details:] and "configuration values" in text[details:]


def test_every_finding_has_a_verdict_class_and_links_to_a_figure(report):
    _, page = report
    items = [a for tag, a in page.tags if tag == "li" and "finding" in a.get("class", "")]
    assert len(items) >= 5
    classes = {a["class"].split()[1] for a in items}
    assert classes <= {"verdict-holds", "verdict-fails", "verdict-unknown", "verdict-marginal"}
    targets = [a["href"][1:] for tag, a in page.tags if tag == "a" and a.get("class") == "to-figure"]
    assert len(targets) == len(items) and all(t in page.ids for t in targets)


def test_every_image_is_an_embedded_png(report):
    _, page = report
    images = [a["src"] for tag, a in page.tags if tag == "img"]
    assert len(images) >= 20
    for src in images:
        assert src.startswith("data:image/png;base64,")
        assert base64.b64decode(src.split(",", 1)[1]).startswith(PNG)


def test_nothing_is_fetched_off_the_page(report, quick_run):
    text, page = report
    for tag, attrs in page.tags:
        for name in ("src", "href"):
            value = attrs.get(name, "")
            assert not re.match(r"(https?:)?//", value), (tag, value)
    assert not any(tag in ("script", "link", "iframe", "object") for tag, _ in page.tags)
    assert "@import" not in text and "url(" not in text
    # relative links to the run's files resolve inside the run folder
    files = [a["href"] for tag, a in page.tags if tag == "a" and not a["href"].startswith("#")]
    suffixes = {os.path.splitext(f)[1] for f in files}
    assert {".csv", ".json", ".vtu"} <= suffixes
    assert all((quick_run / f).is_file() for f in files)


def test_the_peak_table_gives_both_supports(report, quick_run):
    text, _ = report
    assert "peak force at B1 [N]" in text and "peak force at B2 [N]" in text
    summary = read_json(quick_run / "simulate" / "summary.json")
    for name in summary["cases"]:
        columns = read_csv(quick_run / "simulate" / f"case_{name}.csv")
        for support in ("B1", "B2"):
            force = np.hypot(columns[f"transmitted_force_y_{support}_N"],
                             columns[f"transmitted_force_z_{support}_N"]).max()
            assert support_peak(columns, support)[0] == force
            assert f"<td>{force:.1f}</td>" in text
        # the summary's peak is the larger of the two supports
        both = max(support_peak(columns, s)[0] for s in ("B1", "B2"))
        assert summary["cases"][name]["peak_transmitted_force_N"] == pytest.approx(both)


def test_caveats_state_the_fluid_against_commercial_ones_and_every_assumed_reason(report):
    text, _ = report
    study = Study.default()
    assert "MRF-132DG" in text and "k_tau = 150 Pa/T²" in text
    for section, params in study.schema.items():
        for name, param in params.items():
            if param.source == "assumed":
                assert document.html.escape(param.doc) in text, f"{section}.{name}"


def test_one_figure_states_how_weak_the_default_fluid_is_everywhere(report):
    # the README, the configuration's comment and the report: the same ratio, computed once
    from dynamics.example import weaker_than_commercial

    text, _ = report
    ratio = f"{weaker_than_commercial(Study.default().si('fluid')['k_tau']):.0f} times"
    readme = (Path(__file__).resolve().parents[1] / "README.md").read_text()
    assert f"about {ratio} weaker" in text and f"about {ratio} weaker" in readme
    assert f"{ratio} less" in Study.default().schema["fluid"]["k_tau"].doc


# --------------------------------------------------------------------------- figures


def test_the_rotor_drawing_follows_the_configuration():
    from mrcal.config.schema.dynamics import resolved_scenario
    scenario = resolved_scenario(Study.default())
    rotor, damper = scenario.rotor.summary(), scenario.damper.summary()
    for positions in ((-0.20, 0.25), (-0.10, 0.40)):
        fig = figure_rotor({**rotor, "support_positions_m": positions}, damper)
        labels = {t.get_text().split("\n")[0]: t.get_position()[0] for t in fig.axes[0].texts}
        assert labels["B1"] == pytest.approx(1e3 * positions[0])
        assert labels["B2"] == pytest.approx(1e3 * positions[1])
        assert f"{1e3 * positions[1]:.0f} mm" in labels


def test_campbell_labels_both_critical_speeds_and_has_rpm_axes():
    from mrcal.stages.campbell import campbell
    result = campbell(Study.default())
    ax = result.figure().axes[0]
    notes = [t.get_text() for t in ax.texts]
    for key, name in (("forward_rad_per_s", "forward"), ("backward_rad_per_s", "backward")):
        for w in result.critical_speeds[key]:
            assert any(n.startswith(f"{name}: {w:.1f} rad/s") and f"{w * 30 / np.pi:.0f} rpm" in n
                       for n in notes)
    assert len(ax.child_axes) == 2  # secondary axes: rpm on top and on the right


def test_runup_titles_are_true_per_case_and_scales_are_shared(quick_run):
    names = ("low", "high", "controlled")
    columns = {n: read_csv(quick_run / "simulate" / f"case_{n}.csv") for n in names}
    critical = read_json(quick_run / "campbell" / "critical_speeds.json")
    figures = runup_figures(columns, critical)
    titles = {k: f.axes[0].get_title() for k, f in figures.items()}
    assert "paper fig. 13" in titles["displacement_low.png"]
    assert "paper fig. 14" in titles["displacement_high.png"]
    assert "paper fig. 18" in titles["displacement_controlled.png"]
    assert "paper fig. 15" in titles["transmitted_force_B2_low.png"]
    assert "paper fig. 16" in titles["transmitted_force_B2_high.png"]
    assert "paper fig." not in titles["transmitted_force_B2_controlled.png"]
    # figs. 15-16 plot what the paper plots: the damping force through damper B2, with the
    # total force into the foundation there as the second line
    fig15 = figures["transmitted_force_B2_low.png"].axes[0]
    assert "Damping force through damper B2" in fig15.get_title()
    damper, total = (next(ln for ln in fig15.lines if ln.get_label() == label).get_ydata()
                     for label in ("damper", "total: cage spring plus damper"))
    np.testing.assert_array_equal(damper, -columns["low"]["damper_force_y_B2_N"])
    np.testing.assert_array_equal(total, columns["low"]["transmitted_force_y_B2_N"])
    for stem in ("displacement", "transmitted_force_B2"):
        limits = {figures[f"{stem}_{n}.png"].axes[0].get_ylim() for n in names}
        assert len(limits) == 1
    labels = " ".join(ax.get_ylabel() + ax.get_xlabel() for f in figures.values() for ax in f.axes)
    assert "µm" in labels and not re.search(r"\bum\b", labels)
    orbits = figures["orbits.png"].axes
    assert len(orbits) == 3 and "at the critical speed" in orbits[1].get_title()


def test_flux_levels_avoid_zero():
    from fem.plots import flux_levels
    levels = flux_levels(np.array([-2.0, 0.0, 3.0]), 16)
    assert levels.size == 16 and np.min(np.abs(levels)) == pytest.approx(3.0 / 16)
    assert np.all(np.diff(levels) > 0)


# --------------------------------------------------------------------------- in a browser


def _browser():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


BROWSER_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync",
                 # any request off the page would fail: no name resolves
                 "--host-resolver-rules=MAP * ~NOTFOUND")


@pytest.mark.skipif(_browser() is None, reason="no headless browser installed (chromium): "
                    "apt-get install chromium to render the report")
def test_the_report_renders_in_a_headless_browser(quick_run, tmp_path):
    import matplotlib.image

    url = (quick_run / "report.html").resolve().as_uri()
    shot = tmp_path / "report.png"
    # one browser start does both: the DOM after loading (stdout) and the screenshot
    dom = subprocess.run([_browser(), *BROWSER_FLAGS, f"--user-data-dir={tmp_path / 'profile'}",
                          "--dump-dom", f"--screenshot={shot}", "--window-size=1280,4000", url],
                         capture_output=True, text=True, timeout=120, check=True).stdout
    page = parse(dom)
    assert "contents" in page.ids and "findings" in page.ids
    verdict_block_checks(dom)
    assert any("verdict-" in a.get("class", "") for tag, a in page.tags if tag == "li")
    images = [a["src"] for tag, a in page.tags if tag == "img"]
    assert len(images) >= 20
    assert all(base64.b64decode(s.split(",", 1)[1]).startswith(PNG) for s in images)
    pixels = matplotlib.image.imread(shot)
    assert pixels.shape[:2] == (4000, 1280)
    # not blank: the page shows text, the verdict colours and figures (many distinct colours)
    rgb = (pixels[..., :3] * 255).astype(int)
    assert rgb.std() > 10
    packed = (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]
    assert np.unique(packed).size > 500
