"""File-system helpers: input files checked before they are read, outputs written atomically.

Inputs (:func:`check_input_file`, :func:`read_bytes`, :func:`read_text`): a path must name a
regular file within a size limit; anything else is one :class:`~lrta_mav.errors.InputError`
that says what the path is (missing, a folder, a named pipe, a device, a socket, too large). A
FIFO never blocks (the file is opened non-blocking and checked again on the open descriptor) and a
device such as ``/dev/urandom`` is never read.

Outputs (:func:`check_output_file`, :func:`write_atomic`): checked before any work starts (the
name fits the file system, no folder is in the way, the nearest existing folder takes new
files); written to a temporary sibling, fsync'ed and renamed, so readers see either the old file
or the whole new one. Temporary names start with ``.NAME.`` and end with :data:`TMP_SUFFIX`;
:func:`remove_stale_temps` cleans up those a killed run left behind.
"""

from __future__ import annotations

import errno
import os
import re
import stat
import tempfile
from pathlib import Path

#: Default size limit for an input file [bytes].
MAX_INPUT_BYTES = 64 * 1024 * 1024
#: Suffix of every temporary file or folder this module creates.
TMP_SUFFIX = ".tmp"
#: Longest file name component this project creates (NAME_MAX 255 less the temporary affixes).
MAX_NAME_BYTES = 255 - 24


def _err(message: str, path: str | os.PathLike[str], field: str | None = None) -> Exception:
    from lrta_mav.errors import InputError

    return InputError(message, source=str(path), field=field)


def _size_text(n: int) -> str:
    if n >= 1024 * 1024:
        return f"{n / (1024 * 1024):.1f} MiB"
    if n >= 1024:
        return f"{n / 1024:.1f} KiB"
    return f"{n} bytes"


def _what(mode: int) -> str | None:
    """What a non-regular file is, in words (None for a regular file)."""
    if stat.S_ISREG(mode):
        return None
    if stat.S_ISDIR(mode):
        return "is a folder, not a file"
    if stat.S_ISFIFO(mode):
        return "is a named pipe (FIFO), not a regular file"
    if stat.S_ISCHR(mode):
        return "is a character device, not a regular file"
    if stat.S_ISBLK(mode):
        return "is a block device, not a regular file"
    if stat.S_ISSOCK(mode):
        return "is a socket, not a regular file"
    return "is not a regular file"


def _os_reason(exc: OSError) -> str:
    reasons = {errno.ENOENT: "no such file", errno.ENOTDIR: "a part of the path is not a folder",
               errno.ENAMETOOLONG: "file name too long", errno.ELOOP: "too many levels of symbolic links"}
    return f"cannot read file: {reasons.get(exc.errno or 0) or exc.strerror or exc}"


def _check_stat(st: os.stat_result, path: str | os.PathLike[str], max_bytes: int) -> None:
    what = _what(st.st_mode)
    if what:
        raise _err(what, path)
    if st.st_size > max_bytes:
        raise _err(f"file is {_size_text(st.st_size)}, larger than the {_size_text(max_bytes)} "
                   f"this kind of file may have", path)


def check_input_file(path: str | os.PathLike[str], *, max_bytes: int = MAX_INPUT_BYTES) -> os.stat_result:
    """Check that ``path`` names a regular file of at most ``max_bytes`` bytes.

    For readers that open the file themselves (pymavlink's tlog reader): call this first.

    Returns
    -------
    os.stat_result
        The file's status (symbolic links followed).

    Raises
    ------
    InputError
        Naming the path and what it is instead: missing, a folder, a FIFO, a device, a socket,
        larger than the limit, not readable.
    """
    try:
        st = os.stat(path)
    except OSError as exc:
        raise _err(_os_reason(exc), path) from None
    except ValueError:  # a NUL in the path
        raise _err("the path holds a NUL character", repr(str(path))) from None
    _check_stat(st, path, max_bytes)
    if not os.access(path, os.R_OK):
        raise _err("cannot read file: permission denied", path)
    return st


def read_bytes(path: str | os.PathLike[str], *, max_bytes: int = MAX_INPUT_BYTES) -> bytes:
    """Read a whole input file, checked as :func:`check_input_file` does.

    The file is opened non-blocking (a FIFO put in its place after the check cannot block the
    open) and its descriptor checked again; at most ``max_bytes + 1`` bytes are ever read.
    """
    check_input_file(path, max_bytes=max_bytes)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise _err(_os_reason(exc), path) from None
    try:
        _check_stat(os.fstat(fd), path, max_bytes)
        os.set_blocking(fd, True)
        chunks: list[bytes] = []
        total = 0
        while True:
            chunk = os.read(fd, min(1 << 20, max_bytes + 1 - total))
            if not chunk:
                break
            chunks.append(chunk)
            total += len(chunk)
            if total > max_bytes:
                raise _err(f"file is larger than the {_size_text(max_bytes)} this kind of file may have", path)
    except OSError as exc:
        raise _err(_os_reason(exc), path) from None
    finally:
        os.close(fd)
    return b"".join(chunks)


def read_text(path: str | os.PathLike[str], *, max_bytes: int = MAX_INPUT_BYTES) -> str:
    """Read a UTF-8 text file for the user (a leading byte-order mark is dropped).

    Raises
    ------
    InputError
        Naming the file: what is wrong with the path (:func:`check_input_file`), or the file is
        not UTF-8 text (with the line of the first bad byte).
    """
    raw = read_bytes(path, max_bytes=max_bytes)
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw.count(b"\n", 0, exc.start) + 1
        raise _err(f"not a UTF-8 text file (byte 0x{raw[exc.start]:02x} at line {line})", path) from None


def _name_problem(name: str) -> str | None:
    if len(os.fsencode(name)) > MAX_NAME_BYTES:
        return f"file name is {len(os.fsencode(name))} bytes long; at most {MAX_NAME_BYTES} are accepted"
    return None


def check_output_path(path: str | os.PathLike[str], *, folder: bool = False, field: str | None = None) -> Path:
    """Check, before any work starts, that an output file (or folder) can be created at ``path``.

    The name and every missing parent must fit the file system, nothing on the way may be a file
    where a folder is needed (or a folder where the output file goes), and the nearest existing
    folder must take new files (checked by creating and removing an empty temporary file in it;
    nothing else is created).

    Parameters
    ----------
    path : path-like
        The output file, or with ``folder=True`` the output folder.
    field : str, optional
        The option that gave the path (``--plot``), for the message.

    Returns
    -------
    pathlib.Path
        ``path`` as a Path.

    Raises
    ------
    InputError
        One line naming the path and what is wrong with it.
    """
    p = Path(path)
    text = str(path)
    if not text or "\x00" in text:
        raise _err("not a usable path", repr(text), field)
    for part in p.parts:
        why = _name_problem(part)
        if why:
            raise _err(why, path, field)
    if len(os.fsencode(os.path.abspath(text))) > 4000:
        raise _err("path is too long", path, field)
    try:
        if p.exists() or p.is_symlink():
            st = os.stat(p)
            if folder and not stat.S_ISDIR(st.st_mode):
                raise _err("exists and is not a folder", path, field)
            if not folder and stat.S_ISDIR(st.st_mode):
                raise _err("is a folder; give a file name", path, field)
            if not folder and not stat.S_ISREG(st.st_mode):
                raise _err(_what(st.st_mode) or "is not a regular file", path, field)
        parent = p if folder else p.parent
        probe_dir = parent
        while not probe_dir.exists():
            if probe_dir.is_symlink():
                raise _err(f"{probe_dir} is a broken symbolic link", path, field)
            probe_dir = probe_dir.parent
        if not probe_dir.is_dir():
            raise _err(f"{probe_dir} is a file, not a folder", path, field)
        fd, tmp = tempfile.mkstemp(prefix=".lrta-mav-probe.", suffix=TMP_SUFFIX, dir=probe_dir)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        raise _err(f"cannot create files there: {exc.strerror or exc}", path, field) from None
    return p


def _make_parents(dest: Path) -> None:
    try:
        dest.parent.mkdir(parents=True, exist_ok=True)
    except (FileExistsError, NotADirectoryError):
        for parent in (dest.parent, *dest.parent.parents):
            if parent.exists() and not parent.is_dir():
                raise OSError(errno.ENOTDIR, f"{parent} is a file, not a folder") from None
        raise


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

    Raises
    ------
    InputError
        The file cannot be written (names the file and the system's reason); no temporary file
        is left behind.
    """
    dest = Path(path)
    raw = data.encode("utf-8") if isinstance(data, str) else data
    try:
        _make_parents(dest)
        fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(dest.name), suffix=TMP_SUFFIX, dir=dest.parent)
    except OSError as exc:
        raise _err(f"cannot write file: {exc.strerror or exc}", path) from None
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
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        if isinstance(exc, OSError):
            raise _err(f"cannot write file: {exc.strerror or exc}", path) from None
        raise


def _temp_prefix(name: str) -> str:
    """``.NAME.PID.``: the prefix of this process's temporary files for ``name``."""
    return f".{name[:MAX_NAME_BYTES]}.{os.getpid()}."


_TEMP_NAME = re.compile(r"^\.(?P<base>.+?)(?:\.(?P<pid>[0-9]+))?\.(?P<rand>[A-Za-z0-9_]+)(?P<old>\.old)?\.tmp$")


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError):
        return True
    return True


def _stale(name: str, bases: set[str] | None) -> bool:
    """Is ``name`` a temporary of this module whose writer is gone (for one of ``bases``)?"""
    m = _TEMP_NAME.match(name)
    if m is None or (bases is not None and m.group("base") not in bases):
        return False
    pid = m.group("pid")
    if pid is None:  # written before temporaries carried their writer's pid: only for known bases
        return bases is not None
    return not _pid_alive(int(pid))


def _remove(path: Path) -> bool:
    import shutil

    try:
        if path.is_dir() and not path.is_symlink():
            shutil.rmtree(path)
        else:
            path.unlink()
    except OSError:
        return False
    return True


def remove_stale_temps(folder: str | os.PathLike[str], names: set[str] | None = None) -> list[Path]:
    """Remove temporary files and folders that a killed run of this module left in ``folder``.

    A temporary is named ``.NAME.PID.RANDOM.tmp`` (``.NAME.PID.RANDOM.old.tmp`` for a replaced
    output set); it is stale when process PID no longer runs. With ``names``, only temporaries of
    those names are considered, and those without a PID (written by older versions) count as
    stale too.

    Returns
    -------
    list of pathlib.Path
        What was removed.
    """
    base = Path(folder)
    try:
        entries = sorted(base.iterdir())
    except OSError:
        return []
    return [e for e in entries if _stale(e.name, names) and _remove(e)]


def _fsync_dir(path: Path) -> None:
    try:
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _write_durable(path: Path, data: str | bytes) -> None:
    with open(path, "wb") as f:
        f.write(data.encode("utf-8") if isinstance(data, str) else data)
        f.flush()
        os.fsync(f.fileno())
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o666 & ~umask)


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux ``renameat2(RENAME_EXCHANGE)``); False where unsupported."""
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    fn.argtypes = [ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint]
    fn.restype = ctypes.c_int
    at_fdcwd, rename_exchange = -100, 2
    if fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False
    raise OSError(err, os.strerror(err), str(b))


def _needs_per_file(dest: Path) -> str | None:
    """Why ``dest`` cannot be replaced as a whole (None when it can)."""
    if dest == Path.cwd() or dest.parent == dest:
        return "the output folder is the current folder or the root"
    if os.path.ismount(dest):
        return "the output folder is a mount point"
    try:
        with os.scandir(dest) as it:
            for e in it:
                if e.is_dir(follow_symlinks=False):
                    return f"the output folder holds a sub-folder ({e.name})"
    except OSError:
        return None
    return None


def write_file_set(folder: str | os.PathLike[str], files: dict[str, str | bytes]) -> str:
    """Write a set of files into ``folder`` so that readers see the old set or the new one, never a mix.

    The new files are written (and fsync'ed) into a temporary sibling folder
    ``.FOLDER.PID.RANDOM.tmp``, together with hard links to every other file already in
    ``folder``; the two folders are then swapped in one atomic step (``renameat2`` with
    ``RENAME_EXCHANGE`` on Linux; elsewhere two renames, and a run killed between them leaves the
    old set as ``.FOLDER.PID.RANDOM.old.tmp``, which the next run puts back), and the old one is
    removed. Temporaries that a killed run left behind are removed first
    (:func:`remove_stale_temps`).

    When ``folder`` cannot be swapped (it is the current folder, a mount point, or holds a
    sub-folder), each file is replaced on its own with :func:`write_atomic` (no file is ever
    partial, but a kill can leave a mix of old and new files); the return value says so.

    Parameters
    ----------
    folder : path-like
        The output folder (created with its parents if needed).
    files : dict of name -> str or bytes
        File names (no folders) and their content (``str`` as UTF-8).

    Returns
    -------
    str
        ``"exchange"``, ``"rename"`` (the set was replaced as a whole) or ``"per-file"``.

    Raises
    ------
    InputError
        The folder cannot be written (names it and the system's reason).
    """
    dest = Path(os.path.abspath(folder))
    parent = dest.parent
    try:
        _recover_set(dest)
        remove_stale_temps(parent, {dest.name})
        if dest.exists():
            if not dest.is_dir():
                raise _err("exists and is not a folder", folder)
            remove_stale_temps(dest, set(files))
            why = _needs_per_file(dest)
            if why:
                for name, data in files.items():
                    write_atomic(dest / name, data)
                return "per-file"
        parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(tempfile.mkdtemp(prefix=_temp_prefix(dest.name), suffix=TMP_SUFFIX, dir=parent))
    except OSError as exc:
        raise _err(f"cannot write the output folder: {exc.strerror or exc}", folder) from None
    try:
        for name, data in files.items():
            _write_durable(tmp / name, data)
        if dest.exists():
            try:
                with os.scandir(dest) as it:
                    for e in it:
                        if e.name not in files and not _TEMP_NAME.match(e.name):
                            os.link(e.path, tmp / e.name, follow_symlinks=False)
            except OSError:  # no hard links here: replace file by file
                _remove(tmp)
                for name, data in files.items():
                    write_atomic(dest / name, data)
                return "per-file"
            os.chmod(tmp, stat.S_IMODE(os.stat(dest).st_mode))
            _fsync_dir(tmp)
            if _exchange(tmp, dest):
                method = "exchange"
            else:
                old = parent / (tmp.name[: -len(TMP_SUFFIX)] + ".old" + TMP_SUFFIX)
                os.rename(dest, old)
                try:
                    os.rename(tmp, dest)
                except BaseException:
                    os.rename(old, dest)
                    raise
                tmp = old
                method = "rename"
            _fsync_dir(parent)
            _remove(tmp)  # now the old set
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o777 & ~umask)
            _fsync_dir(tmp)
            os.rename(tmp, dest)
            _fsync_dir(parent)
            method = "rename"
    except BaseException as exc:
        _remove(tmp)
        if isinstance(exc, OSError):
            raise _err(f"cannot write the output folder: {exc.strerror or exc}", folder) from None
        raise
    return method


def _recover_set(dest: Path) -> None:
    """Put back an old output set that a run killed between its two renames left aside."""
    if dest.exists():
        return
    try:
        entries = sorted(dest.parent.iterdir())
    except OSError:
        return
    for e in entries:
        m = _TEMP_NAME.match(e.name)
        if m and m.group("old") and m.group("base") == dest.name and e.is_dir():
            os.rename(e, dest)
            return
