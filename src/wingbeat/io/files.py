"""Single files written all or nothing, and JSON without NaN.

A kill -9 in the middle of ``Path.write_text`` leaves a truncated file that looks like a
result; :func:`write_text_atomic` writes a temporary sibling and renames it over the target
(``os.replace`` is atomic on POSIX and Windows), so a reader sees the old file or the new
one. JSON has no NaN or infinity: :func:`dumps_json` refuses them with the key that holds
one instead of writing ``NaN`` (invalid JSON) or ``null`` (a silent hole).
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from pathlib import Path

import numpy as np

from wingbeat.errors import ModelDivergedError


def plain(obj, where: str = ""):
    """Numpy scalars and arrays -> plain Python; a NaN or infinity raises ModelDivergedError.

    ``where`` is the key path so far, reported in the error (``models.full.mean_lift_N``).
    """
    if isinstance(obj, dict):
        return {k: plain(v, f"{where}.{k}" if where else str(k)) for k, v in obj.items()}
    if isinstance(obj, np.ndarray):
        obj = obj.tolist()
    if isinstance(obj, (list, tuple)):
        return [plain(v, f"{where}[{i}]") for i, v in enumerate(obj)]
    if isinstance(obj, (np.bool_, bool)):
        return bool(obj)
    if isinstance(obj, (np.floating, float)):
        v = float(obj)
        if not math.isfinite(v):
            raise ModelDivergedError(
                where or "result", f"is {v}: the model diverged or overflowed; nothing was saved"
            )
        return v
    if isinstance(obj, np.integer):
        return int(obj)
    return obj


def dumps_json(obj, indent: int | None = 2) -> str:
    """JSON text of ``obj`` (numpy values converted); non-finite numbers are an error."""
    return json.dumps(plain(obj), indent=indent, allow_nan=False)


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` through a temporary sibling and a rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def write_via_temporary(path: str | Path, write, suffix: str | None = None) -> Path:
    """``write(tmp)`` into a temporary sibling of ``path`` (named ``...suffix``, default the
    path's own), then rename it over ``path``; nothing is left behind if ``write`` fails."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.stem}.", suffix=suffix or path.suffix)
    os.close(fd)
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def save_figure_atomic(fig, path: str | Path, **kwargs) -> Path:
    """``fig.savefig`` through a temporary sibling and a rename (a killed save leaves no half PNG)."""
    return write_via_temporary(path, lambda tmp: fig.savefig(tmp, **kwargs))


def save_npz_atomic(path: str | Path, arrays: dict) -> Path:
    """``numpy.savez`` of ``arrays`` through a temporary sibling and a rename."""
    return write_via_temporary(path, lambda tmp: np.savez(tmp, **arrays), suffix=".tmp.npz")


def write_parquet_atomic(frame, path: str | Path) -> Path:
    """Write a pandas DataFrame as Parquet (pyarrow) through a temporary sibling and a rename."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        from wingbeat.errors import InputError

        raise InputError(
            str(path), "writing Parquet needs pyarrow: pip install 'wingbeat[cluster]'"
        ) from None
    return write_via_temporary(
        path,
        lambda tmp: pq.write_table(pa.Table.from_pandas(frame, preserve_index=False), tmp),
        ".parquet.tmp",
    )
