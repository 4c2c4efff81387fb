"""Output folders: safe names, checks before any work, and saves that are all or nothing.

* The case name is a label, never a path: :func:`slug` makes a folder name of it (``name =
  "../../x"`` used to write outside ``results/``).
* :func:`check_out_dir` runs before the computation, so a bad ``--out`` (an existing file,
  a path under a file, an unwritable place, ``""``, the working folder) is one clean
  error instead of a traceback after minutes of work.
* :func:`atomic_output_dir` writes the run into a temporary sibling folder and swaps it in
  whole (Linux ``renameat2(RENAME_EXCHANGE)``; elsewhere two renames, with recovery of the
  old folder if a kill falls between them). A kill at any moment leaves the old run or the
  new one, never a mix. Entries of the old folder that are not part of its run (the
  ``fly/`` and ``study/`` subfolders under ``results/CASE``, a user's notes) are carried
  over by hard links, so replacing a run never deletes them. The run's files are listed in
  the marker file :data:`MARKER`, which also tells a wingbeat output folder from others.
* The marker also names the folder's **owner** (``preset:fruitfly-earth``, ``file:/abs/my.toml``,
  ``validate:vortex``, ...): :func:`check_out_dir` refuses, before any work, to replace the
  results of another owner unless ``overwrite`` (``--overwrite``) is given, so two cases never
  silently share a folder. Rerunning the same case file (edited or not) replaces its own run.
* Default folders are named after what was run (:func:`wingbeat.cases.case_label`: the case file's stem or the
  preset's name), not after the ``name`` inside a TOML file, so an exported and edited preset
  never lands in the preset's folder.
"""

from __future__ import annotations

import ctypes
import json
import os
import re
import shutil
import tempfile
from collections.abc import Callable, Iterable, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING

from wingbeat.errors import InputError

if TYPE_CHECKING:
    import xarray as xr

#: Written last into every saved run folder: the list of the run's files.
MARKER = ".wingbeat-run.json"
#: Files of runs saved before the marker existed (recognised, replaced, never carried over).
LEGACY_RUN_FILES = (
    "case.toml",
    "timeseries.nc",
    "timeseries.csv",
    "summary.json",
    "trajectory.nc",
    "trajectory.csv",
    "wingbeat.csv",
    "optimum.json",
)
#: Temporary folders of saves (``.NAME.tmp-PID-...``, ``.NAME.old-PID-...``): never carried over.
_TEMPORARY = re.compile(r"^\..+\.(tmp|old)-\d+-")
#: Files that mark a folder as wingbeat output even without the marker.
#: The state a long flight saves in its output folder every wingbeat (``wingbeat fly --aero full-coupled``).
FLY_CHECKPOINT = "fly-checkpoint.npz"
_OUTPUT_HINTS = ("summary.json", "study.csv", "optimum.json", MARKER, FLY_CHECKPOINT)


def slug(name: str) -> str:
    """A folder name of a case name: ``[A-Za-z0-9._-]`` only, no leading dot, at most 80 chars.

    Separators, ``..``, spaces and control characters become ``-``; an empty result is
    ``case``. ``"fruitfly-earth"`` stays as it is.
    """
    s = re.sub(r"[^A-Za-z0-9._-]+", "-", str(name))
    s = re.sub(r"\.{2,}", "-", s).strip(".-")[:80].strip(".-")
    return s or "case"


def default_out(case_name: str, *sub: str) -> Path:
    """``results/<slug>/<sub...>``, the default output folder of a command."""
    return Path("results", slug(case_name), *sub)


def folder_owner(folder: Path) -> str | None:
    """The owner named in ``folder``'s marker (None: no marker, or a run saved before owners existed)."""
    try:
        owner = json.loads((Path(folder) / MARKER).read_text(encoding="utf-8")).get("owner")
    except (OSError, ValueError, AttributeError):
        return None
    return owner if isinstance(owner, str) else None


def check_owner(folder: Path, owner: str | None, overwrite: bool, flag: str = "--out") -> None:
    """Refuse to replace another owner's results in ``folder`` unless ``overwrite``."""
    previous = folder_owner(folder) if owner is not None and Path(folder).is_dir() else None
    if previous is not None and previous != owner and not overwrite:
        raise InputError(
            flag,
            f"{folder} holds the results of {previous}, not of {owner}; "
            "pass --overwrite to replace them, or choose another --out",
        )


def is_output_folder(path: Path) -> bool:
    """True for an empty folder, a wingbeat output folder, or one holding only such subfolders."""
    entries = list(path.iterdir())
    if not entries or any((path / h).is_file() for h in _OUTPUT_HINTS):
        return True
    return all(e.is_dir() and not e.is_symlink() and is_output_folder(e) for e in entries)


def _probe_writable(folder: Path, flag: str, target: Path) -> None:
    """Create and remove a temporary folder in ``folder``: the only sure test (root ignores modes)."""
    try:
        os.rmdir(tempfile.mkdtemp(dir=folder, prefix=".wingbeat-probe-"))
    except OSError as exc:
        raise InputError(
            flag, f"cannot write {target}: folder {folder} is not writable ({exc.strerror})"
        ) from None


def check_out_dir(
    out, flag: str = "--out", replace: bool = True, owner: str | None = None, overwrite: bool = False
) -> Path:
    """Check an output folder before any work; return it as a Path.

    Refuses an empty name, an existing file, a path under a file, a place that cannot be
    written, the working folder or one of its parents, (with ``replace``, for folders a
    save swaps whole) an existing folder with content that is not wingbeat output, and (with
    ``owner``) a folder holding another owner's results unless ``overwrite``.
    """
    if out is None or not str(out).strip():
        raise InputError(flag, "is empty; give the output folder's name")
    p = Path(out)
    if p.exists() and not p.is_dir():
        raise InputError(flag, f"{p} is an existing file, not a folder")
    resolved = p.resolve()
    if replace and Path.cwd().resolve().is_relative_to(resolved):
        raise InputError(
            flag, f"{p} is the working folder or a parent of it; a save replaces the folder whole"
        )
    ancestor = resolved if p.is_dir() else resolved.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise InputError(flag, f"{p} lies under {ancestor}, which is a file")
    if p.is_dir():
        if replace and not is_output_folder(p):
            raise InputError(
                flag, f"{p} is a folder with other content than wingbeat output; choose a new or empty folder"
            )
        check_owner(p, owner, overwrite, flag)
        _probe_writable(resolved.parent if replace else resolved, flag, p)
    else:
        _probe_writable(ancestor, flag, p)
    return p


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _pid_alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _leftovers(parent: Path, name: str, kind: str) -> list[Path]:
    """Temporary folders of killed saves of ``name`` (their writer's pid is dead)."""
    out = []
    for p in parent.glob(f".{name}.{kind}-*"):
        m = re.match(rf"^\.{re.escape(name)}\.{kind}-(\d+)-", p.name)
        if m and not _pid_alive(int(m.group(1))):
            out.append(p)
    return out


def recover(target: Path) -> None:
    """Undo what a killed save left: restore a moved-away old run, remove temporary folders."""
    parent, name = target.parent, target.name
    if not parent.is_dir():
        return
    old = _leftovers(parent, name, "old")
    if old and not target.exists():
        os.rename(old.pop(), target)
    for p in old + _leftovers(parent, name, "tmp"):
        shutil.rmtree(p, ignore_errors=True)


def _run_files(folder: Path) -> set[str]:
    """Names of the entries of ``folder`` that belong to its run (marker, else legacy names)."""
    try:
        return set(json.loads((folder / MARKER).read_text(encoding="utf-8"))["files"]) | {MARKER}
    except (OSError, ValueError, KeyError, TypeError):
        return {n for n in LEGACY_RUN_FILES if (folder / n).exists()} | {p.name for p in folder.glob("*.png")}


def _link_or_copy(src: str, dst: str) -> None:
    try:
        os.link(src, dst)
    except OSError:
        shutil.copy2(src, dst)


def _carry_over(old: Path, new: Path) -> None:
    """Hard-link into ``new`` the entries of ``old`` that are not part of its run."""
    own = _run_files(old)
    for entry in old.iterdir():
        if entry.name in own or (new / entry.name).exists() or _TEMPORARY.match(entry.name):
            continue  # the run's own files, replaced ones, and temporary folders of other saves
        if entry.is_dir() and not entry.is_symlink():
            shutil.copytree(entry, new / entry.name, symlinks=True, copy_function=_link_or_copy)
        elif entry.is_symlink():
            os.symlink(os.readlink(entry), new / entry.name)
        else:
            _link_or_copy(str(entry), str(new / entry.name))


def _exchange(a: Path, b: Path) -> bool:
    """Swap two folders atomically (Linux renameat2 RENAME_EXCHANGE); False if unsupported."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (22, 38, 95):  # EINVAL, ENOSYS, EOPNOTSUPP: the file system cannot exchange
        return False
    raise OSError(err, os.strerror(err), str(b))


def _swap_in(tmp: Path, target: Path) -> None:
    """Put ``tmp`` in place of ``target``, atomically where the system allows."""
    if not target.exists():
        os.rename(tmp, target)
        return
    if _exchange(tmp, target):
        shutil.rmtree(tmp, ignore_errors=True)  # tmp now holds the old run
        return
    old = target.parent / f".{target.name}.old-{os.getpid()}-{os.urandom(4).hex()}"
    os.rename(target, old)  # a kill here is undone by recover()
    os.rename(tmp, target)
    shutil.rmtree(old, ignore_errors=True)


@contextmanager
def atomic_output_dir(target: str | Path, owner: str | None = None):
    """Yield a temporary sibling folder to write a run into; on success swap it in for ``target``.

    On an exception nothing changes (the temporary folder is removed). The files written are
    listed in :data:`MARKER` inside the new folder, with ``owner`` (see :func:`check_owner`).
    """
    target = Path(target).resolve()
    if Path.cwd().resolve().is_relative_to(target):
        raise InputError(
            "out", f"{target} is the working folder or a parent of it; a save replaces the folder whole"
        )
    target.parent.mkdir(parents=True, exist_ok=True)
    recover(target)
    tmp = Path(tempfile.mkdtemp(dir=target.parent, prefix=f".{target.name}.tmp-{os.getpid()}-"))
    os.chmod(tmp, 0o777 & ~_umask())  # mkdtemp makes 0700; a results folder gets the usual mode
    try:
        yield tmp
        files = sorted(p.name for p in tmp.iterdir())
        marker = {"files": files, **({"owner": owner} if owner is not None else {})}
        (tmp / MARKER).write_text(json.dumps(marker, indent=1) + "\n", encoding="utf-8")
        if target.is_dir():
            _carry_over(target, tmp)
        _swap_in(tmp, target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


#: Writes one or more files into a run folder and returns their names (relative to it).
Writer = Callable[[Path], Iterable[str | Path]]


def save_run(
    out_dir: str | Path, writers: Sequence[Writer], figures: Writer | None = None, owner: str | None = None
) -> list[Path]:
    """The one save of every result: its writers, then its figures, all or nothing.

    Everything goes into the temporary folder of :func:`atomic_output_dir`, which then
    replaces ``out_dir`` whole (``owner`` in its marker); an exception in any writer or figure
    leaves the previous run intact. Returns the paths written, in the writers' order. Whatever
    can be refused (non-finite values) must be checked before the call.
    """
    out = Path(out_dir)
    names: list[str] = []
    with atomic_output_dir(out, owner=owner) as tmp:
        for write in [*writers, *([figures] if figures is not None else [])]:
            names += [str(Path(p).relative_to(tmp)) if Path(p).is_absolute() else str(p) for p in write(tmp)]
    return [out / n for n in names]


def text_writer(name: str, text: str) -> Writer:
    """A :data:`Writer` of one UTF-8 text file."""

    def write(folder: Path) -> list[str]:
        (folder / name).write_text(text, encoding="utf-8")
        return [name]

    return write


def netcdf_writer(name: str, dataset: xr.Dataset) -> Writer:
    """A :data:`Writer` of one netCDF file of ``dataset``."""

    def write(folder: Path) -> list[str]:
        dataset.to_netcdf(folder / name)
        return [name]

    return write
