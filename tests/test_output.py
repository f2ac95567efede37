"""Outputs are written whole: a failure while writing never leaves a truncated or partial file."""

import json
import os

import numpy as np
import pytest

from mrcal.io import output


def test_csv_round_trip_keeps_12_digits(tmp_path):
    path = tmp_path / "a.csv"
    values = np.array([1.0 / 3.0, 2.5e-9, -7.0])
    output.write_csv(path, {"x_m": values, "film": ["top", "bottom", "top"]})
    back = output.read_csv(path)
    assert back["x_m"] == pytest.approx(values, rel=1e-11)
    assert list(back["film"]) == ["top", "bottom", "top"]


def test_a_failed_write_keeps_the_previous_file_and_leaves_no_temporary(tmp_path, monkeypatch):
    path = tmp_path / "a.csv"
    output.write_csv(path, {"x_m": [1.0, 2.0]})
    before = path.read_bytes()

    def interrupted(src, dst):
        raise KeyboardInterrupt  # as if the user pressed Ctrl-C just before the rename

    monkeypatch.setattr(os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        output.write_csv(path, {"x_m": np.arange(100000.0)})
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["a.csv"]


def test_unequal_columns_are_refused_before_writing(tmp_path):
    with pytest.raises(ValueError, match="unequal length"):
        output.write_csv(tmp_path / "b.csv", {"t_s": [0, 1], "y_m": [0]})
    assert not (tmp_path / "b.csv").exists()


def test_json_converts_numpy_and_writes_null_for_nan(tmp_path):
    path = output.write_json(tmp_path / "c.json", {"a": np.float64(1.5), "b": np.arange(2),
                                                   "c": float("nan")})
    assert json.loads(path.read_text()) == {"a": 1.5, "b": [0, 1], "c": None}


def test_files_get_the_mode_of_an_ordinary_file_not_the_0600_of_a_temporary(tmp_path):
    path = output.write_text(tmp_path / "d.txt", "x")
    ordinary = tmp_path / "e.txt"
    ordinary.write_text("x")  # what open() gives under the current umask
    assert path.stat().st_mode & 0o777 == ordinary.stat().st_mode & 0o777


@pytest.mark.parametrize("widgets", [True, False])
def test_progress_in_a_kernel_is_tqdms_widget_or_nothing(monkeypatch, widgets):
    # a library caller in Jupyter: the widget where ipywidgets can draw it, else no bar (a
    # text bar on a cell's stderr is noise); the command line's choice always wins
    import sys
    import types

    from mrcal.io import progress

    shell = types.SimpleNamespace(config={"IPKernelApp": {}})
    monkeypatch.setitem(sys.modules, "IPython", types.SimpleNamespace(get_ipython=lambda: shell))
    monkeypatch.setitem(sys.modules, "ipywidgets", types.ModuleType("ipywidgets") if widgets
                        else None)
    monkeypatch.setattr(progress, "_enabled", None)
    assert progress.enabled() is widgets
    if widgets:
        from tqdm.notebook import tqdm as widget
        assert progress.tqdm_class() is widget
    monkeypatch.setattr(progress, "_enabled", False)           # mrcal ... --quiet
    assert not progress.enabled() and progress.bar(3).__class__.__name__ == "_Silent"
    shell.config = {}                                         # a terminal IPython: no widget
    monkeypatch.setattr(progress, "_enabled", None)
    assert not progress.enabled()


def test_a_signal_during_a_write_is_raised_once_the_file_is_whole(tmp_path, monkeypatch):
    """SIGTERM while a file's temporary exists (a run stopped mid-save) leaves no stray
    ``.name.XXXX.tmp`` in the result folder: the signal waits for the rename, then stops."""
    import os
    import signal

    from mrcal.io import interrupts, output

    rename = os.replace

    def signalled_rename(source, target):
        os.kill(os.getpid(), signal.SIGTERM)       # arrives while the temporary exists
        rename(source, target)

    previous = interrupts.install()
    try:
        monkeypatch.setattr(output.os, "replace", signalled_rename)
        with pytest.raises(interrupts.Terminated):
            output.write_text(tmp_path / "summary.json", "{}")
    finally:
        monkeypatch.undo()
        interrupts.restore(previous)
    assert (tmp_path / "summary.json").read_text() == "{}"
    assert [p.name for p in tmp_path.iterdir()] == ["summary.json"]
