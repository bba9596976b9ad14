"""Running the command line case after case for the fuzz suite (tests/fuzz), with limits.

:class:`CliWorker` keeps one child interpreter that runs ``lrta_mav.cli.main(argv)`` for each
case (so a case costs milliseconds, not an interpreter start and a kernel load), under an address
space limit, and measures each case: exit code, stdout, stderr, wall and CPU time, peak resident
memory (Linux ``VmHWM``, reset before every case through ``/proc/self/clear_refs``). A case that
runs past its timeout is SIGKILLed with its worker, which is then restarted.
"""

from __future__ import annotations

import json
import os
import select
import signal
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

#: ``LRTA_MAV_FUZZ=long`` selects the long profile (a separate command, not in the default run).
LONG = os.environ.get("LRTA_MAV_FUZZ") == "long"
#: Examples per test: a plan case costs about a second when the file is good (search, checks,
#: map; ``three_targets_tight`` several), the other commands' cases milliseconds. The default
#: profile keeps 4 per example mission (20 plan cases) to bound the suite's CPU time.
PLAN_EXAMPLES = 150 if LONG else 4
OTHER_EXAMPLES = 500 if LONG else 40
PROFILE = "fuzz-long" if LONG else "fuzz-default"


def register_profiles() -> None:
    """Register the two Hypothesis profiles (no deadline: the suite measures time itself)."""
    from hypothesis import HealthCheck, settings

    common = dict(deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                                         HealthCheck.filter_too_much])
    settings.register_profile("fuzz-default", max_examples=OTHER_EXAMPLES, **common)  # type: ignore[arg-type]
    settings.register_profile("fuzz-long", max_examples=OTHER_EXAMPLES, **common)  # type: ignore[arg-type]

_WORKER = r'''
import contextlib, io, json, os, resource, sys, time, traceback
sys.path.insert(0, os.environ["FUZZ_ROOT"])
from lrta_mav import cli

def hwm_kb():
    try:
        with open("/proc/self/status") as f:
            for line in f:
                if line.startswith("VmHWM:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss

def reset_hwm():
    try:
        with open("/proc/self/clear_refs", "w") as f:
            f.write("5")
    except OSError:
        pass

out_fd = os.fdopen(os.dup(1), "w")
for line in sys.stdin:
    argv = json.loads(line)
    out, err = io.StringIO(), io.StringIO()
    reset_hwm()
    t0, c0 = time.monotonic(), time.process_time()
    code = None
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = cli.main(argv)
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
        except BaseException:
            traceback.print_exc()
            code = 1
    res = {"code": code, "out": out.getvalue()[-20000:], "err": err.getvalue()[-20000:],
           "wall": time.monotonic() - t0, "cpu": time.process_time() - c0, "rss_mb": hwm_kb() / 1024}
    out_fd.write(json.dumps(res) + "\n")
    out_fd.flush()
'''


@dataclass(frozen=True)
class CaseResult:
    """What one command-line run did."""

    argv: tuple[str, ...]
    code: int | None
    out: str
    err: str
    wall_s: float
    cpu_s: float
    rss_mb: float
    timed_out: bool = False


def _limit(mem_bytes: int) -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (mem_bytes, mem_bytes))
    os.setsid()


class CliWorker:
    """A child interpreter that runs the CLI case after case (module docstring)."""

    def __init__(self, cwd: Path, mem_bytes: int = 6 * 1024 ** 3) -> None:
        self.cwd = cwd
        self.mem_bytes = mem_bytes
        self.cases = 0
        self.restarts = 0
        self.proc: subprocess.Popen[str] | None = None
        self._start()

    def _start(self) -> None:
        env = {**os.environ, "FUZZ_ROOT": str(ROOT), "PYTHONHASHSEED": "0"}
        mem = self.mem_bytes
        self.proc = subprocess.Popen([sys.executable, "-c", _WORKER], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                     stderr=subprocess.DEVNULL, text=True, cwd=self.cwd, env=env,
                                     preexec_fn=lambda: _limit(mem))

    def run(self, argv: list[str], timeout_s: float) -> CaseResult:
        """Run one case; a case past ``timeout_s`` is killed (``timed_out``)."""
        assert self.proc is not None and self.proc.stdin is not None and self.proc.stdout is not None
        self.cases += 1
        t0 = time.monotonic()
        self.proc.stdin.write(json.dumps(argv) + "\n")
        self.proc.stdin.flush()
        ready, _, _ = select.select([self.proc.stdout], [], [], timeout_s)
        line = self.proc.stdout.readline() if ready else ""
        if not line:
            dead = self.proc.poll() is not None
            self.kill()
            self._start()
            self.restarts += 1
            return CaseResult(tuple(argv), None, "", "worker died" if dead else "timeout",
                              time.monotonic() - t0, 0.0, 0.0, timed_out=not dead)
        r = json.loads(line)
        return CaseResult(tuple(argv), r["code"], r["out"], r["err"], r["wall"], r["cpu"], r["rss_mb"])

    def kill(self) -> None:
        if self.proc is not None and self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGKILL)
            self.proc.wait(timeout=30)
        self.proc = None

    def close(self) -> None:
        if self.proc is not None and self.proc.stdin is not None:
            try:
                self.proc.stdin.close()
                self.proc.wait(timeout=30)
            except (OSError, subprocess.TimeoutExpired):
                self.kill()
        self.proc = None
