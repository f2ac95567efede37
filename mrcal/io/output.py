"""Whole-file writers: every output is written to a temporary name, then renamed.

An interrupted run therefore never leaves a truncated CSV, JSON or PNG behind: a file either has
its previous content or its complete new content.
"""

import csv
import io
import json
import os
import tempfile
from pathlib import Path

import numpy as np

from mrcal.io import interrupts
from mrcal.io.folder import record_written


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


_FILE_MODE = 0o666 & ~_umask()  # what open() would give; mkstemp alone gives 0600


def _atomic_write(path, data: bytes):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    # held: a signal between the temporary's creation and its rename (or its removal) would
    # leave a stray .tmp in the result folder; it is raised once the file is whole
    with interrupts.whole():
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
        try:
            os.fchmod(fd, _FILE_MODE)
            with os.fdopen(fd, "wb") as handle:
                handle.write(data)
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        record_written(path)
    return path


def write_bytes(path, data):
    """Write ``data`` (bytes) to ``path`` whole."""
    return _atomic_write(path, bytes(data))


def write_text(path, text):
    """Write ``text`` (UTF-8) to ``path`` whole."""
    return _atomic_write(path, text.encode("utf-8"))


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.ndarray):
        return _jsonable(value.tolist())
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    if isinstance(value, float) and not np.isfinite(value):
        return None  # JSON has no NaN/inf; null says "not available"
    return value


def write_json(path, obj):
    """Write ``obj`` as indented JSON; numpy scalars and arrays become plain numbers and lists."""
    return write_text(path, json.dumps(_jsonable(obj), indent=2) + "\n")


def write_csv(path, columns):
    """Write equal-length columns ``{name_unit: values}`` as CSV with a header row.

    Numbers are written with 12 significant digits; text columns are written as they are.
    """
    names = list(columns)
    data = [np.atleast_1d(np.asarray(columns[name])) for name in names]
    lengths = {len(column) for column in data}
    if len(lengths) > 1:
        raise ValueError(f"columns of unequal length: {dict(zip(names, map(len, data)))}")
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    writer.writerow(names)
    cells = [
        [f"{v:.12g}" for v in column] if column.dtype.kind in "fiu" else [str(v) for v in column]
        for column in data
    ]
    writer.writerows(zip(*cells))
    return write_text(path, buffer.getvalue())


def read_json(path):
    """The JSON content of ``path``, or None when the file is missing or not JSON."""
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None


def read_csv(path):
    """Read a CSV written by :func:`write_csv` into ``{name: array}`` (numbers where possible)."""
    with open(path, newline="", encoding="utf-8") as handle:
        rows = list(csv.reader(handle))
    header, body = rows[0], rows[1:]
    out = {}
    for i, name in enumerate(header):
        column = [row[i] for row in body]
        try:
            out[name] = np.array(column, dtype=float)
        except ValueError:
            out[name] = np.array(column)
    return out


def save_figure(fig, path, dpi=130):
    """Save a matplotlib figure as PNG at ``path`` whole (the figure is not registered with
    pyplot, so there is nothing to close)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi, bbox_inches="tight")
    return write_bytes(path, buffer.getvalue())
