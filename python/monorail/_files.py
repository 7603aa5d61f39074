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

__all__ = ["atomic_write", "check_output_dir"]


def _shown(path: Path | str) -> str:
    text = str(path)
    return text if len(text) <= 80 else text[:77] + "..."


def check_output_dir(out: Path, names: Iterable[str], force: bool, field: str = "--out") -> None:
    """Refuse an output directory before a run rather than after it.

    Parameters
    ----------
    out : Path
        The directory the results go to (created after the run when missing).
    names : iterable of str
        The file names the run writes there.
    force : bool
        Replace existing results of those names.
    field : str
        The option named in errors.

    Raises
    ------
    ValueError
        ``out`` is a symbolic link or not a directory; it holds results and ``force`` is
        false; or neither it nor its nearest existing parent can be written.
    """
    if out.is_symlink():
        raise ValueError(f"{field}: must not be a symbolic link, got {_shown(out)}")
    if out.exists():
        if not out.is_dir():
            raise ValueError(f"{field}: must be a directory, got {_shown(out)}")
        present = sorted(n for n in names if os.path.lexists(out / n))
        if present and not force:
            listed = ", ".join(present[:3]) + (", ..." if len(present) > 3 else "")
            raise ValueError(
                f"{field}: {_shown(out)} holds results ({listed}); use --force to replace them"
            )
        target = out
    else:
        target = out.parent
        while not target.exists():
            if target.is_symlink():  # a dangling link on the way
                raise ValueError(f"{field}: {_shown(target)} is a broken symbolic link")
            target = target.parent
        if not target.is_dir():
            raise ValueError(f"{field}: {_shown(target)} is not a directory")
    if not os.access(target, os.W_OK | os.X_OK):
        raise ValueError(f"{field}: cannot write to {_shown(target)} (permission denied)")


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
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path
