"""Ahead-of-time build of the kernels into a Python extension module (numba's ``pycc``).

A warm ``lrta-mav solve`` then loads one shared library instead of importing numba (which alone
costs about 0.3 s of CPU) and its cache. The module is built from the very same sources as the
just-in-time kernels (:mod:`.source`), with the signatures of :mod:`.examples`, for this machine's
CPU, into the per-digest cache folder. Run as ``python -m lrta_mav.planner.kernels.aot FOLDER NAME``
(what :func:`lrta_mav.planner.kernels.load` does, in a child process, under a lock); needs numba's
``pycc`` and a C compiler.
"""

from __future__ import annotations

import sys
from pathlib import Path


def build(folder: Path, name: str) -> Path:
    """Compile every entry point into ``folder/<name><extension suffix>``; returns that path."""
    import warnings

    import numba
    from numba import types

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pycc's own deprecation notice
        from numba.pycc import CC

    import lrta_mav.planner.kernels.jit  # noqa: F401  (registers the plain functions with numba)
    from lrta_mav.planner.kernels import source
    from lrta_mav.planner.kernels.examples import example_args

    returns = {
        "lrta_run": types.int64, "ida_run": types.int64,
        "subset_bound": types.UniTuple(types.int64, 2), "pair_bound": types.UniTuple(types.int64, 2),
        "reach_fill": types.void, "reach_frontier": types.int64, "reach_extend": types.int64,
    }
    cc = CC(name)
    cc.output_dir = str(folder)
    cc.target_cpu = "host"
    cc.use_nrt = False  # the kernels allocate nothing (see jit.py)
    cc.verbose = False
    for entry, args in example_args().items():  # every entry point of records.ENTRY_POINTS
        sig = returns[entry](*(numba.typeof(a) for a in args))
        cc.export(entry, sig)(getattr(source, entry))
    folder.mkdir(parents=True, exist_ok=True)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        cc.compile()
    return Path(cc.output_file)


def main(argv: list[str]) -> int:
    folder, name = Path(argv[0]), argv[1]
    build(folder, name)
    return 0


if __name__ == "__main__":  # pragma: no cover - run in a child process by kernels.load
    sys.exit(main(sys.argv[1:]))
