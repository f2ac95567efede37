"""A notebook that follows the README's API example, executed headless (nbclient): results and
figures show themselves inline with no magic, reprs are short, nothing is printed as noise, and
nothing is written until ``.save``. Needs the ``notebook`` extra (nbclient, nbformat,
ipykernel); it skips without it."""

import json

import pytest

nbformat = pytest.importorskip("nbformat", reason="the notebook extra is not installed: "
                                                   "pip install '.[notebook]'")
nbclient = pytest.importorskip("nbclient", reason="the notebook extra is not installed: "
                               "pip install '.[notebook]'")
pytest.importorskip("ipykernel", reason="the notebook extra is not installed: "
                                        "pip install '.[notebook]'")

# The README's example on the quick settings and a 0.2 s profile (still through the critical
# speed): a few seconds. Cells that end in a result display it.
CELLS = [
    """import json
from pathlib import Path
import mrcal
out = Path("out")
study = mrcal.Study.default().with_values({"speed.end_time_s": 0.2, "speed.ramp_start_s": 0.0,
                                           "speed.ramp_duration_s": 0.2})""",
    "cal = mrcal.calibrate(study, mrcal.CalibrateOptions(quick=True))\ncal",
    "camp = mrcal.campbell(study)\ncamp",
    "runs = mrcal.simulate(study, law=cal.law, options=mrcal.SimulateOptions(quick=True))\nruns",
    "runs['low']",
    "mrcal.compare(cal)",
    "fig = runs.plot()\nfig",
    "cal.plot()",
    'print(json.dumps(sorted(str(p) for p in Path(".").rglob("*"))))',
    'cal.save(out / "cal")\nruns.save(out / "sim")',
]
DISPLAYED = [1, 2, 3, 4, 5, 6, 7]   # the cells whose last line is a result or a figure
LISTING = 8


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    work = tmp_path_factory.mktemp("notebook")
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in CELLS])
    client = nbclient.NotebookClient(notebook, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(work)}})
    client.execute()
    return notebook, work


def _outputs(notebook, index):
    return notebook.cells[index].outputs


def test_every_result_and_figure_renders_inline_as_a_png(executed):
    notebook, _ = executed
    for index in DISPLAYED:
        data = [o.get("data", {}) for o in _outputs(notebook, index)
                if o.output_type in ("execute_result", "display_data")]
        assert any("image/png" in d for d in data), (CELLS[index], data)


def test_reprs_are_one_short_line_without_arrays(executed):
    notebook, _ = executed
    for index in DISPLAYED[:5]:
        text = next(o.data["text/plain"] for o in _outputs(notebook, index)
                    if o.output_type == "execute_result")
        # a line a reader takes in at once; whole arrays are thousands of characters
        assert "\n" not in text and len(text) < 400 and "array(" not in text, text


def test_nothing_is_printed_as_noise(executed):
    notebook, _ = executed
    streams = [o for cell in notebook.cells for o in cell.outputs if o.output_type == "stream"]
    assert [o.text for o in streams if o.name == "stderr"] == []


def test_nothing_is_written_until_save(executed):
    notebook, work = executed
    listing = json.loads("".join(o.text for o in _outputs(notebook, LISTING)
                                 if o.output_type == "stream"))
    assert listing == []
    written = {p.relative_to(work).parts[:2] for p in work.rglob("*") if p.is_file()}
    assert written == {("out", "cal"), ("out", "sim")}
    assert (work / "out" / "cal" / "calibration.json").is_file()
    assert (work / "out" / "sim" / "summary.json").is_file()
