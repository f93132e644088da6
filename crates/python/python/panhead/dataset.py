"""Datasets of the paper's study (Table 2): ``generate`` one in a folder, ``load`` one.

A dataset folder is what ``panhead dataset generate`` writes: ``manifest.json``, one
record per run under ``runs/`` and, once complete, the tables ``runs``, ``table3`` and
``table4`` as CSV and Parquet.
"""

import csv
import json
import os

from ._panhead import generate as _generate

__all__ = ["generate", "load", "TABLES"]

#: The tables of a complete dataset folder.
TABLES = ("runs", "table3", "table4")

#: Columns that hold text in the ``runs`` table (every other column is numeric).
_TEXT_COLUMNS = {"disturbed"}


def generate(out, scenario, speed_kmh, count, *, seed=1, threads=None,
             keep_signals=False, progress=None):
    """Generates (or resumes) a dataset in the folder ``out``: the same files, bit for
    bit, as ``panhead dataset generate --scenario S --speed V --count N --seed SEED``.

    ``scenario`` is ``"sc1"``, ``"sc2"``, ``"sc3"``, a TOML file's path or a dict of
    its keys; ``threads`` defaults to every core. ``progress`` is a callable
    ``(done, total)`` (a ``tqdm`` bar's ``update`` wrapped, say), called on this thread.
    Ctrl-C raises ``KeyboardInterrupt`` once the runs in flight end; the finished runs
    stay and a rerun resumes. Returns the manifest as a dict.
    """
    return _generate(os.fspath(out), scenario, speed_kmh, count, seed=seed,
                     threads=threads, keep_signals=keep_signals, progress=progress)


def _number(text):
    try:
        return int(text)
    except ValueError:
        return float(text)


def _read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows:
        raise ValueError(f"{path}: empty (no header)")
    header, body = rows[0], rows[1:]
    columns = {name: [] for name in header}
    for line, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}:{line}: {len(row)} fields, the header has {len(header)}")
        for name, cell in zip(header, row):
            try:
                columns[name].append(cell if name in _TEXT_COLUMNS else _number(cell))
            except ValueError:
                raise ValueError(f"{path}:{line}: column {name}: {cell!r} is not a number") from None
    return columns


def _array(values):
    """A column as an array without loss: integers as int64, or uint64 where they pass
    int64's range (seeds), anything else float64."""
    import numpy as np

    if values and all(isinstance(v, int) for v in values):
        return np.array(values, dtype=np.uint64 if max(values) > np.iinfo(np.int64).max else np.int64)
    return np.array(values, dtype=np.float64)


def load(folder, *, pandas=None):
    """The tables of a complete dataset folder: ``{"manifest": dict, "runs": ...,
    "table3": ..., "table4": ...}``.

    Tables are pandas DataFrames when pandas can be imported (or ``pandas=True``), and
    dicts of NumPy arrays without it (``pandas=False``); either way the values are those
    of the files to the last bit (the CSVs are read with round-trip precision).
    """
    import numpy as np

    folder = os.fspath(folder)
    manifest_path = os.path.join(folder, "manifest.json")
    if not os.path.isfile(manifest_path):
        raise ValueError(f"{folder}: not a dataset folder (no manifest.json)")
    with open(manifest_path) as f:
        manifest = json.load(f)
    if not manifest.get("complete"):
        raise ValueError(f"{folder}: the dataset is not complete; finish it with generate()")
    if pandas is None:
        try:
            import pandas as _pd  # noqa: F401
            pandas = True
        except ImportError:
            pandas = False
    out = {"manifest": manifest}
    for name in TABLES:
        path = os.path.join(folder, name + ".csv")
        if not os.path.isfile(path):
            raise ValueError(f"{path}: missing from a complete dataset")
        columns = _read_csv(path)
        arrays = {k: (v if k in _TEXT_COLUMNS else _array(v)) for k, v in columns.items()}
        if pandas:
            import pandas as pd
            out[name] = pd.DataFrame(arrays)
        else:
            out[name] = arrays
    return out
