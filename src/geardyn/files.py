"""Writing files: atomically (temporary file in the target folder, then rename), so a
reader never sees a half-written file; and whole output folders, so that a reader sees
all of one run's files or none of them. The lowest layer: any module may use it."""

from __future__ import annotations

import contextlib
import errno
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

MANIFEST = "manifest.json"  # the files of the run that wrote the folder
_TEMP_FILE = re.compile(r"^\..+\.[A-Za-z0-9_]{8}$")  # atomic_write's mkstemp names
_STAGING = ".staging-"
_OLD = ".old-"


def cache_folder(cache: bool | str | Path) -> Path | None:
    """The folder of geardyn's disk cache: ``cache`` itself if a path, $GEARDYN_CACHE or
    ~/.cache/geardyn if True, None (nothing cached) if False."""
    if not cache:
        return None
    if isinstance(cache, bool):
        return Path(os.environ.get("GEARDYN_CACHE", Path.home() / ".cache" / "geardyn"))
    return Path(cache)


def cached_arrays(filename: str, compute, cache: bool | str | Path, what: str) -> dict:
    """The arrays (name -> ndarray) of ``compute()``, kept on disk as ``filename`` (an
    .npz in ``cache_folder(cache)``) and read from there when a readable copy exists.

    ``filename`` must name the inputs completely (a hash of them): the entry is never
    checked against them. An unreadable entry is computed again and rewritten
    (atomically, so a reader never sees half of one). ``what``: what is computed, for
    the one-line notice that a computation starts."""
    import zipfile

    import numpy as np

    from .notices import notice

    folder = cache_folder(cache)
    if folder is not None:
        path = folder / filename
        if path.exists():
            try:
                with np.load(path) as d:
                    return {k: np.array(d[k]) for k in d.files}
            except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
                pass
    notice(f"computing {what}; " + (f"cached in {folder} for next time"
                                    if folder is not None else "not cached"))
    arrays = compute()
    if folder is not None:
        def write(tmp):
            with open(tmp, "wb") as fh:  # a file object: np.savez would append .npz to a name
                np.savez(fh, **arrays)

        atomic_write(path, write)
    return arrays


def atomic_write(path: str | Path, write) -> Path:
    """Call ``write(tmp_path)`` then rename tmp_path to ``path`` (same folder)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600; results are ordinary files
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _alive(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _owner_pid(name: str, marker: str) -> int | None:
    m = re.search(re.escape(marker) + r"(\d+)-", name)
    return int(m.group(1)) if m else None


def _manifest(folder: Path) -> set[str]:
    try:
        return set(json.loads((folder / MANIFEST).read_text(encoding="utf-8"))["files"])
    except (OSError, ValueError, KeyError, TypeError):
        return set()


def _foreign(folder: Path, owned: set[str]) -> list[Path]:
    """Entries of ``folder`` that no run wrote (the user's own files), temporaries aside."""
    return [p for p in folder.iterdir()
            if p.name not in owned and p.name != MANIFEST and not _TEMP_FILE.match(p.name)]


def clean_stale(out: str | Path) -> None:
    """Remove what killed runs left beside and in ``out``: staging folders and old copies
    of processes that no longer run (files of the user's own in an old copy are moved back
    into ``out``), and atomic_write temporaries in ``out``.

    Parameters
    ----------
    out : str or Path
        The output folder.
    """
    out = Path(out)
    parent = out.parent
    if parent.is_dir():
        for p in parent.glob(f".{glob_escape(out.name)}.*"):
            for marker in (_STAGING, _OLD):
                if p.name.startswith(f".{out.name}{marker}") and p.is_dir():
                    pid = _owner_pid(p.name, marker)
                    if pid is not None and pid != os.getpid() and _alive(pid):
                        continue
                    if marker == _OLD and not out.exists():
                        os.replace(p, out)  # killed between the two renames: restore it
                        continue
                    if marker == _OLD and out.is_dir():
                        for f in _foreign(p, _manifest(p)):
                            if not (out / f.name).exists():
                                f.replace(out / f.name)
                    shutil.rmtree(p, ignore_errors=True)
    if out.is_dir():
        import time

        for p in out.iterdir():
            # a temporary's writer is unknown: one unchanged for a minute is abandoned
            try:
                if (p.is_file() and _TEMP_FILE.match(p.name)
                        and time.time() - p.stat().st_mtime > STALE_S):
                    p.unlink()
            except OSError:
                pass


STALE_S = 60.0  # an atomic_write temporary unchanged this long was left by a killed run


def glob_escape(name: str) -> str:
    """``name`` with glob wildcards escaped.

    Parameters
    ----------
    name : str
        A file name.

    Returns
    -------
    str
        The name as a glob pattern that matches only itself.
    """
    return re.sub(r"([*?\[])", r"[\1]", name)


def check_writable(out: str | Path) -> None:
    """OSError (EACCES, naming the folder) unless ``out`` can be created or replaced.

    Parameters
    ----------
    out : str or Path
        The output folder (it may not exist yet).
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise NotADirectoryError(errno.ENOTDIR, "not a folder", str(out))
    parent = out.parent
    parent.mkdir(parents=True, exist_ok=True)
    for folder in (parent, out) if out.exists() else (parent,):
        if not os.access(folder, os.W_OK | os.X_OK):
            raise PermissionError(errno.EACCES, "read-only folder", str(folder))


@contextlib.contextmanager
def staged_folder(out: str | Path) -> Iterator[Path]:
    """Write a run's outputs into a temporary sibling folder, swapped in for ``out`` at the
    end, so a reader sees all of one run's files or none (never new and old mixed).

    Checks first that ``out`` can be written (before anything is computed), removes what
    killed runs left behind, and yields the staging folder. On success the previous
    ``out`` is replaced; files in it that no run wrote (not in its manifest,
    ``manifest.json``) are kept. On an exception the staging folder is removed
    and ``out`` is left as it was.

    Parameters
    ----------
    out : str or Path
        The output folder.

    Yields
    ------
    Path
        The folder to write into.
    """
    out = Path(out)
    check_writable(out)
    clean_stale(out)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out.name}{_STAGING}{os.getpid()}-", dir=out.parent))
    try:
        yield tmp
        commit_folder(tmp, out)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def commit_folder(tmp: Path, out: Path) -> None:
    """Swap the finished staging folder ``tmp`` in for ``out`` (see staged_folder).

    Writes ``tmp/manifest.json`` (the run's files), renames ``out`` aside and ``tmp`` to
    ``out``, moves the user's own files from the old folder over, and removes the rest.

    Parameters
    ----------
    tmp : Path
        The staging folder, complete.
    out : Path
        The output folder (it may not exist).
    """
    files = sorted(p.name for p in tmp.iterdir())
    atomic_write(tmp / MANIFEST, lambda t: t.write_text(
        json.dumps({"files": files}, indent=1) + "\n", encoding="utf-8"))
    os.chmod(tmp, 0o777 & ~_umask())
    if not out.exists():
        os.replace(tmp, out)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{out.name}{_OLD}{os.getpid()}-", dir=out.parent))
    old.rmdir()
    os.replace(out, old)  # from here until the next rename, no `out`: a reader sees none
    os.replace(tmp, out)
    for f in _foreign(old, _manifest(old) | set(files)):
        if not (out / f.name).exists():
            f.replace(out / f.name)
    shutil.rmtree(old, ignore_errors=True)


def _umask() -> int:
    u = os.umask(0)
    os.umask(u)
    return u
