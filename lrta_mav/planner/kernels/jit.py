"""The kernels compiled just in time by numba, with numba's on-disk cache in a folder per source digest.

numba stamps a cached function with its own source file only, while the kernels inline the tree
and heuristic functions of other files; keeping the cache in a folder named after the digest of
every compiled source (:func:`lrta_mav.planner.kernels.source_digest`) means an edit anywhere gives
a fresh folder, never a stale load. Importing this module imports numba and registers the plain
functions of :func:`~lrta_mav.planner.kernels.source.jitable_functions` with it (numba's own
registry; nothing is written); :func:`compile_entry_points` decorates the entry points.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numba
import numpy as np
from numba.extending import overload, register_jitable

from lrta_mav.planner import hvalue
from lrta_mav.planner.kernels import source
from lrta_mav.planner.kernels.records import ENTRY_POINTS

for _fn in source.jitable_functions():
    if _fn is hvalue.quotient:
        continue
    # inlined by LLVM: a call passing the records flattened costs dozens of arguments
    register_jitable(forceinline=True)(_fn)


@overload(hvalue.quotient)
def _quotient(a: Any, b: Any) -> Callable[[Any, Any], Any]:
    # numpy's division: IEEE a / b, as Python's, without the divisor test of numba's ``/``
    # (numba wants the implementation's parameters annotated as the overload's)
    def impl(a: Any, b: Any) -> Any:
        return np.true_divide(a, b)

    return impl


def compile_entry_points(cache_dir: Path | None) -> dict[str, Callable[..., object]]:
    """numba dispatchers of :data:`~lrta_mav.planner.kernels.records.ENTRY_POINTS`, cached in ``cache_dir``.

    ``None`` keeps numba's own cache choice. Compilation itself happens at each one's first call.
    """
    config: Any = numba.config
    old = config.CACHE_DIR
    if cache_dir is not None:
        config.CACHE_DIR = str(cache_dir)
    try:
        # no reference counting (the kernels allocate nothing; counting the arrays of every record passed
        # to a helper cost two thirds of the run time)
        options: dict[str, Any] = {"cache": True, "_nrt": False}
        return {name: numba.njit(**options)(getattr(source, name)) for name in ENTRY_POINTS}
    finally:
        config.CACHE_DIR = old
