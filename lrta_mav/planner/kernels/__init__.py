"""The compiled search kernels: one set of sources, loaded ahead-of-time compiled or compiled just in time.

:func:`load` returns a :class:`Kernels` whose attributes are the entry points of
:mod:`.source` (``lrta_run``, ``ida_run``, ``subset_bound``, ``pair_bound`` and the first-sensing
table builders). Modes (argument, or the environment variable ``LRTA_MAV_KERNELS``):

``aot``
    An extension module built once by numba's ``pycc`` into the cache folder
    (``$XDG_CACHE_HOME/lrta-mav`` or ``~/.cache/lrta-mav``), named after the digest of every compiled
    source, so an edited source is never loaded stale. Loading it needs neither numba nor a
    compiler: a warm command starts in a fraction of a second. Building it needs both (about a
    minute, once).
``jit``
    numba compiles the same functions at first use, caching machine code in a folder named after
    the same digest.
``auto`` (the default)
    ``aot`` when the module is built or can be built here (numba's ``pycc``, a C compiler and the
    Python headers), else ``jit``. A failed build is remembered (a ``FAILED`` file beside it) and
    not retried for the same sources.

Importing this package loads nothing; :func:`load` does the work (and warms every search entry
point up, so that compiling or loading is done before any search clock starts).
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import logging
import os
import platform
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

MODES = ("auto", "aot", "jit")
ENV_MODE = "LRTA_MAV_KERNELS"
#: The files whose text decides the compiled code (relative to the planner package).
SOURCES = ("tree.py", "hvalue.py", "kernels/records.py", "kernels/source.py", "kernels/examples.py",
           "kernels/jit.py", "kernels/aot.py")
#: Longest an ahead-of-time build may take before it is given up [s].
BUILD_TIMEOUT_S = 900.0

_log = logging.getLogger(__name__)
_loaded: dict[str, Kernels] = {}


@dataclass(frozen=True)
class Kernels:
    """A loaded set of kernels.

    Attributes
    ----------
    mode : str
        ``aot`` or ``jit``: what was loaded.
    load_s : float
        Wall time the load took (building, compiling, cache loading and the warm-up) [s].
    lrta_run, ida_run, subset_bound, pair_bound, reach_fill, reach_frontier, reach_extend : callable
        The entry points (see :mod:`.source`).
    """

    mode: str
    load_s: float
    lrta_run: Callable[..., Any]
    ida_run: Callable[..., Any]
    subset_bound: Callable[..., Any]
    pair_bound: Callable[..., Any]
    reach_fill: Callable[..., Any]
    reach_frontier: Callable[..., Any]
    reach_extend: Callable[..., Any]


def cache_root() -> Path:
    """``$XDG_CACHE_HOME/lrta-mav`` (or ``~/.cache/lrta-mav``): the planner's cache folder."""
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "lrta-mav"


def package_root() -> Path:
    """The folder that holds the ``lrta_mav`` package these kernels belong to."""
    return Path(__file__).resolve().parents[3]


@lru_cache(maxsize=1)
def source_digest() -> str:
    """SHA-1 of the compiled sources, the Python version and the machine (names the cache folders).

    numba's version is not part of it: an ahead-of-time module built by another numba runs the
    same sources, and numba's own cache index checks its version.
    """
    here = Path(__file__).resolve().parent.parent
    h = hashlib.sha1()
    for rel in SOURCES:
        h.update(rel.encode())
        h.update((here / rel).read_bytes())
    h.update(f"{sys.version_info[:2]}|{platform.machine()}|{sys.implementation.cache_tag}".encode())
    return h.hexdigest()


def _module_name(digest: str) -> str:
    return f"_lrta_kernels_{digest[:16]}"


def _aot_folder(digest: str) -> Path:
    return cache_root() / f"aot-{digest[:16]}"


def _aot_path(digest: str) -> Path:
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    return _aot_folder(digest) / (_module_name(digest) + suffix)


def _jit_folder(digest: str) -> Path:
    return cache_root() / f"jit-{digest[:16]}"


def is_cached(mode: str) -> bool:
    """Whether the ``aot`` module or the ``jit`` machine-code cache of today's sources is on disk.

    ``jit`` with ``NUMBA_CACHE_DIR`` set is never known to be cached (numba chooses its files there).
    """
    digest = source_digest()
    if mode == "aot":
        return _aot_path(digest).exists()
    if mode == "jit":
        return not os.environ.get("NUMBA_CACHE_DIR") and _jit_folder(digest).exists()
    raise ValueError(f"unknown kernel mode {mode!r}; choose aot or jit")


def aot_buildable() -> str | None:
    """Why an ahead-of-time build cannot run here (``None`` when it can)."""
    import shutil
    import sysconfig

    if importlib.util.find_spec("numba") is None:
        return "numba is not installed"
    cc = os.environ.get("CC", "cc").split()[0]
    if shutil.which(cc) is None and shutil.which("gcc") is None:
        return "no C compiler (cc or gcc) on PATH"
    inc = sysconfig.get_paths().get("include")
    if not inc or not (Path(inc) / "Python.h").exists():
        return "the Python development headers (Python.h) are missing"
    return None


def _build_aot(digest: str) -> Path | None:
    """Build the extension for ``digest`` (under a lock, in a child process); ``None`` on failure."""
    import subprocess
    import tempfile

    folder = _aot_folder(digest)
    target = _aot_path(digest)
    failed = folder / "FAILED"
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        _log.warning("lrta-mav: cannot create the kernel cache folder %s (%s); compiling just in time", folder,
                     exc.strerror)
        return None
    lock_path = folder / "build.lock"
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        fcntl = None  # type: ignore[assignment]
    with open(lock_path, "w") as lock:
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        if target.exists():
            return target
        if failed.exists():
            return None
        _log.warning("lrta-mav: building the compiled planner kernels once for this machine "
                     "(about a minute; cached in %s)", folder)
        with tempfile.TemporaryDirectory(dir=folder) as tmp:
            try:
                # run from the folder holding this very package: ``-m`` puts the working directory
                # first on the path, and another checkout there would be compiled under this digest
                out = subprocess.run([sys.executable, "-m", "lrta_mav.planner.kernels.aot", tmp,
                                      _module_name(digest)], capture_output=True, text=True,
                                     timeout=BUILD_TIMEOUT_S, env=dict(os.environ, **{ENV_MODE: "jit"}),
                                     cwd=package_root())
                ok = out.returncode == 0
                why = (out.stderr or out.stdout).strip().splitlines()[-1:] if not ok else []
            except (OSError, subprocess.TimeoutExpired) as exc:
                ok, why = False, [str(exc)]
            built = Path(tmp) / target.name
            if ok and built.exists():
                os.replace(built, target)
                return target
        reason = why[0] if why else "no module produced"
        try:
            failed.write_text(reason + "\n")
        except OSError:
            pass
        _log.warning("lrta-mav: the ahead-of-time kernel build failed (%s); compiling just in time instead "
                     "(delete %s to retry)", reason, failed)
        return None


def _load_aot_module(path: Path, name: str) -> Any:
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise ImportError(f"cannot load {path}")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _entry(ns: Any, mode: str, t0: float, warm: bool) -> Kernels:
    from lrta_mav.planner.kernels.records import ENTRY_POINTS

    fns = {name: getattr(ns, name) for name in ENTRY_POINTS}
    k = Kernels(mode=mode, load_s=0.0, **fns)
    if warm:  # compile (or load numba's cache) now, not inside a search
        from lrta_mav.planner.kernels.examples import warm_up

        warm_up(k)
    return Kernels(mode=mode, load_s=time.perf_counter() - t0, **fns)


def _load_jit(digest: str, t0: float) -> Kernels:
    from types import SimpleNamespace

    from lrta_mav.planner.kernels.jit import compile_entry_points

    def compiled(cache: Path | None) -> Kernels:
        return _entry(SimpleNamespace(**compile_entry_points(cache)), "jit", t0, warm=True)

    if os.environ.get("NUMBA_CACHE_DIR"):
        return compiled(None)  # the user chose numba's cache folder; numba stamps by source file there
    try:
        import fcntl
        cache_root().mkdir(parents=True, exist_ok=True)
        lock = open(cache_root() / f"jit-{digest[:16]}.lock", "w")
    except (ImportError, OSError):  # not POSIX, or a read-only cache: compile unlocked
        return compiled(_jit_folder(digest))
    with lock:
        # one process compiles (about 40 s of CPU) while another that starts meanwhile waits, then
        # loads numba's cache instead of compiling the same code again
        fcntl.flock(lock, fcntl.LOCK_EX)
        return compiled(_jit_folder(digest))


def load(mode: str | None = None) -> Kernels:
    """The kernels in ``mode`` (default: ``$LRTA_MAV_KERNELS`` or ``auto``), loaded once per process.

    Raises
    ------
    ValueError
        An unknown mode.
    RuntimeError
        ``aot`` was asked for and cannot be built here.
    """
    mode = mode or os.environ.get(ENV_MODE) or "auto"
    if mode not in MODES:
        raise ValueError(f"unknown kernel mode {mode!r} (from {ENV_MODE}?); choose one of {', '.join(MODES)}")
    if mode in _loaded:
        return _loaded[mode]
    t0 = time.perf_counter()
    digest = source_digest()
    k: Kernels | None = None
    if mode in ("auto", "aot"):
        path = _aot_path(digest)
        if not path.exists():
            why = aot_buildable()
            if why is None:
                built = _build_aot(digest)
                path = built if built is not None else path
            elif mode == "aot":
                raise RuntimeError(f"cannot build the ahead-of-time kernels: {why}")
        if path.exists():
            try:
                # machine code loaded with the module: nothing to warm up (a type mismatch would show
                # at once in the tests that run every entry point on both builds)
                k = _entry(_load_aot_module(path, _module_name(digest)), "aot", t0, warm=False)
            except (ImportError, OSError, TypeError) as exc:
                if mode == "aot":
                    raise RuntimeError(f"cannot load the ahead-of-time kernels {path}: {exc}") from None
                _log.warning("lrta-mav: the compiled kernels in %s do not load (%s); compiling just in time",
                             path, exc)
        elif mode == "aot":
            raise RuntimeError("the ahead-of-time kernel build failed (see the warning above)")
    if k is None:
        k = _load_jit(digest, t0)
    _loaded[mode] = k
    return k
