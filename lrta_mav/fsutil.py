"""File-system helpers: atomic writes, so that a failed run never leaves a partial file."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> None:
    """Write ``data`` to ``path`` atomically.

    The data goes to a temporary file in the same folder, is flushed and fsync'ed, then renamed
    over ``path``: readers see either the old file or the whole new one, never a part.

    Parameters
    ----------
    path : path-like
        Destination file.
    data : str or bytes
        Content; ``str`` is written as UTF-8 with ``\\n`` line ends untouched.
    """
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
    try:
        # mkstemp creates the file 0600; give it the usual mode (0666 less the umask)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, dest)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def read_text(path: str | os.PathLike[str]) -> str:
    """Read a UTF-8 text file for the user.

    Raises
    ------
    InputError
        Naming the file: it cannot be read (with the system's reason) or is not UTF-8 text.
    """
    from lrta_mav.errors import InputError

    try:
        return Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise InputError(f"cannot read file: {exc.strerror or exc}", source=str(path)) from None
    except UnicodeDecodeError:
        raise InputError("not a UTF-8 text file", source=str(path)) from None
