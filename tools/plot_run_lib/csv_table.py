"""Fast reading of a numeric CSV file with a header row into a dict of numpy columns."""

import warnings

import numpy as np


class CsvError(Exception):
    """A CSV file cannot be read (missing, no header, or unparsable)."""


def read_header(path):
    """Column names of the first line of `path`, stripped of whitespace."""
    try:
        with open(path, "r", encoding="utf-8") as handle:
            first = handle.readline()
    except OSError as err:
        raise CsvError(f"cannot open {path}: {err.strerror}") from err
    names = [name.strip() for name in first.strip().split(",")]
    if not first.strip() or any(not name for name in names):
        raise CsvError(f"{path}: first line is not a comma-separated header: {first.strip()!r}")
    return names


def _load_numeric(path, ncols, usecols, dtype=float):
    """loadtxt (C parser, fast); falls back to genfromtxt for empty fields or a truncated last line."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # "input contained no data" on header-only files
        try:
            data = np.loadtxt(path, delimiter=",", skiprows=1, usecols=usecols, dtype=dtype, ndmin=2)
            return data, None
        except ValueError as err:
            first_error = str(err)
        if dtype is not float:
            raise CsvError(f"{path}: {first_error}")
        data = np.genfromtxt(path, delimiter=",", skip_header=1, usecols=usecols, dtype=float,
                             invalid_raise=False, filling_values=np.nan)
    data = np.atleast_2d(data) if data.size else np.empty((0, ncols))
    if data.ndim == 2 and data.shape[1] != ncols and data.size:
        data = data.reshape(-1, ncols)
    return data, f"{path}: irregular rows ({first_error}); unparsable rows were skipped"


def read_csv_table(path, text_columns=()):
    """Returns (columns, note): columns maps each header name to a 1-D array (float, or str for the
    names in text_columns); note is None or a warning about rows that had to be skipped."""
    names = read_header(path)
    numeric = [i for i, name in enumerate(names) if name not in text_columns]
    columns = {}
    note = None
    if numeric:
        data, note = _load_numeric(path, len(numeric), numeric)
        for k, i in enumerate(numeric):
            columns[names[i]] = data[:, k] if data.size else np.empty(0)
    for i, name in enumerate(names):
        if name in text_columns:
            text, _ = _load_numeric(path, 1, [i], dtype=str)
            columns[name] = text[:, 0] if text.size else np.empty(0, dtype=str)
    lengths = {len(col) for col in columns.values()}
    if len(lengths) > 1:
        raise CsvError(f"{path}: columns have different lengths {sorted(lengths)} (malformed rows)")
    return columns, note
