"""Safe output files: checked before a run, written atomically after it.

A result file is written to a temporary file in its own directory and renamed over its final
name, so an interrupted or failed write (Ctrl-C, a full disk, a killed process) never leaves a
truncated file under that name: the final name holds either the complete new file or whatever
was there before. Existing results are replaced only when asked (``force``), and a symbolic
link is never followed: the ``--out`` directory must be a real directory, and a link inside it
is replaced by the new file rather than written through.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable, Iterable
from pathlib import Path

__all__ = ["atomic_write", "prepare_output_dir", "remove_created"]


def _shown(path: Path | str) -> str:
    text = str(path)
    return text if len(text) <= 80 else text[:77] + "..."


def prepare_output_dir(
    out: Path, names: Iterable[str], force: bool, field: str = "--out"
) -> list[Path]:
    """Make sure results can be written to ``out`` before a run rather than after it.

    The directory (and missing parents) is created and a temporary file written and removed
    in it, so a path that cannot be written fails now.

    Parameters
    ----------
    out : Path
        The directory the results go to.
    names : iterable of str
        The file names the run writes there.
    force : bool
        Replace existing results of those names.
    field : str
        The option named in errors.

    Returns
    -------
    list of Path
        The directories created, deepest first: :func:`remove_created` removes them again
        when the run fails or is interrupted.

    Raises
    ------
    ValueError
        ``out`` is a symbolic link or not a directory; it holds results and ``force`` is
        false; or it cannot be created or written.
    """
    try:
        if out.is_symlink():
            raise ValueError(f"{field}: must not be a symbolic link, got {_shown(out)}")
        if out.exists() and not out.is_dir():
            raise ValueError(f"{field}: must be a directory, got {_shown(out)}")
        if out.is_dir():
            present = sorted(n for n in names if os.path.lexists(out / n))
            if present and not force:
                listed = ", ".join(present[:3]) + (", ..." if len(present) > 3 else "")
                raise ValueError(
                    f"{field}: {_shown(out)} holds results ({listed}); use --force to replace them"
                )
    except OSError as err:
        raise ValueError(f"{field}: cannot use {_shown(out)} ({err.strerror})") from None
    created: list[Path] = []
    missing = out
    while not missing.exists() and not missing.is_symlink():
        created.append(missing)
        missing = missing.parent
    try:
        out.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=out, prefix=".monorail-probe.", suffix=".tmp")
        os.close(fd)
        os.unlink(probe)
    except OSError as err:
        remove_created(created)
        raise ValueError(f"{field}: cannot write to {_shown(out)} ({err.strerror})") from None
    return created


def remove_created(created: list[Path]) -> None:
    """Remove the directories :func:`prepare_output_dir` created, if still empty."""
    for d in created:
        try:
            d.rmdir()
        except OSError:
            return


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Write a file through a temporary file in its directory, then rename it into place.

    Parameters
    ----------
    path : Path
        The final name.
    write : callable
        ``write(tmp)`` writes the whole content to the temporary path ``tmp`` (it must not
        infer the format from the suffix, which is ``.tmp``).

    Returns
    -------
    Path
        ``path``, which holds the complete content; on any error or interrupt the temporary
        file is removed and ``path`` is untouched.
    """
    fd, tmp_name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        write(tmp)
        # mkstemp creates the file private (0600); a result is meant to be shared, so give
        # it the mode a plain open() would: 0666 less the process's umask.
        os.chmod(tmp, 0o666 & ~_UMASK)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def _read_umask() -> int:
    """The process's file-creation mask (read by setting it and putting it back)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


# Read once at import: os.umask can only be read by setting it, which would race with other
# threads creating files if done per write.
_UMASK = _read_umask()
