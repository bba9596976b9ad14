"""The real ArduPlane SITL for tests: find it, run it in a private network namespace, run commands there.

* :func:`sitl_binary` finds the binary: ``$LRTA_MAV_SITL`` or ``../shared/sitl/arduplane`` beside the
  checkout (it is never copied into the repository); :func:`skip_reason` says why the SITL suite
  cannot run here (no binary, no ``unshare``/``ip``, or namespaces not allowed) or None.
* :func:`run_with_sitl` runs a list of steps inside ``unshare -n`` (a private network namespace with
  only loopback, so nothing leaves the machine): it brings ``lo`` up, starts the SITL (``--model plane
  --speedup S --defaults plane.parm --home ... -w`` in a scratch folder; TCP 5760 = SERIAL0, 5762 =
  SERIAL1), waits until it accepts TCP, runs each step (a command line, e.g. ``lrta-mav upload ...
  --connect tcp:127.0.0.1:5760``, optionally interrupted with a signal once a line appears on its
  stderr), and ends the SITL by its process group. Each step's exit code, stdout and stderr come back.

Run this module as ``python -m tests.helpers.sitl --inside REQ.json RES.json`` (that is what
:func:`run_with_sitl` does inside the namespace).
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[2]
#: CMAC, the SITL's usual home (lat, lon, alt AMSL, heading) -- the example missions start north of it.
CMAC_HOME = (-35.363261, 149.165230, 584.0, 353.0)
SITL_PORTS = (5760, 5762, 5763)


def sitl_binary() -> Path | None:
    """The SITL binary (``$LRTA_MAV_SITL`` or ``../shared/sitl/arduplane``), or None."""
    env = os.environ.get("LRTA_MAV_SITL")
    p = Path(env) if env else ROOT.parent / "shared" / "sitl" / "arduplane"
    return p if p.is_file() and os.access(p, os.X_OK) else None


def sitl_defaults(binary: Path) -> Path | None:
    """The defaults file beside the binary (``plane.parm``), or None."""
    p = binary.parent / "plane.parm"
    return p if p.is_file() else None


def namespaces_work() -> bool:
    """True when ``unshare -n`` can make a private network namespace here (needs root) and ``ip`` exists."""
    if shutil.which("unshare") is None or shutil.which("ip") is None:
        return False
    try:
        return subprocess.run(["unshare", "-n", "true"], capture_output=True, timeout=20).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def skip_reason() -> str | None:
    """Why the SITL suite cannot run here, or None when it can."""
    binary = sitl_binary()
    if binary is None:
        return "no ArduPlane SITL binary (set LRTA_MAV_SITL, or put it at ../shared/sitl/arduplane)"
    if sitl_defaults(binary) is None:
        return f"no plane.parm beside {binary}"
    if not namespaces_work():
        return "cannot make a private network namespace (unshare -n needs root and iproute2's ip)"
    return None


@dataclass
class Step:
    """One command run inside the namespace while the SITL runs.

    Attributes
    ----------
    argv : list of str
        The command; ``lrta-mav`` is run as ``python -m lrta_mav`` of this checkout.
    timeout_s : float
        Kill it after this long [s].
    signal_on_line : str or None
        Send ``signal_num`` once a stderr line contains this text ...
    signal_delay_s : float
        ... this long [s] after the line.
    signal_num : int
        The signal (SIGINT by default).
    """

    argv: list[str]
    timeout_s: float = 120.0
    signal_on_line: str | None = None
    signal_delay_s: float = 0.0
    signal_num: int = int(signal.SIGINT)


@dataclass
class StepResult:
    """What a step did."""

    argv: list[str]
    returncode: int
    stdout: str
    stderr: str
    signalled: bool = False
    duration_s: float = 0.0

    def json(self) -> Any:
        """stdout parsed as JSON (for ``--json`` commands)."""
        return json.loads(self.stdout)


@dataclass
class SitlRun:
    """The outcome of :func:`run_with_sitl`."""

    steps: list[StepResult] = field(default_factory=list)
    sitl_command: str = ""
    boot_s: float = 0.0


def run_with_sitl(steps: list[Step], *, speedup: float = 5.0, home: tuple[float, float, float, float] = CMAC_HOME,
                  timeout_s: float = 900.0) -> SitlRun:
    """Start the SITL in a private network namespace, run ``steps`` there, stop it (see the module docstring).

    Raises
    ------
    RuntimeError
        The SITL is not available (see :func:`skip_reason`) or the namespace run failed.
    """
    why = skip_reason()
    if why:
        raise RuntimeError(why)
    binary = sitl_binary()
    assert binary is not None
    work = Path(tempfile.mkdtemp(prefix="lrta_sitl_"))
    try:
        req = {"binary": str(binary), "defaults": str(sitl_defaults(binary)), "workdir": str(work),
               "speedup": speedup, "home": list(home),
               "steps": [s.__dict__ for s in steps]}
        reqf, resf = work / "req.json", work / "res.json"
        reqf.write_text(json.dumps(req))
        env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
        proc = subprocess.run(["unshare", "-n", sys.executable, "-m", "tests.helpers.sitl", "--inside", str(reqf),
                               str(resf)], cwd=ROOT, capture_output=True, text=True, timeout=timeout_s, env=env)
        if proc.returncode != 0 or not resf.exists():
            raise RuntimeError(f"the SITL run failed (exit {proc.returncode}): {proc.stderr[-3000:]}")
        res = json.loads(resf.read_text())
        return SitlRun([StepResult(**r) for r in res["steps"]], res["sitl_command"], res["boot_s"])
    finally:
        shutil.rmtree(work, ignore_errors=True)


# ------------------------------------------------------------------------------ inside the namespace
def _wait_tcp(port: int, timeout_s: float) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1.0):
                return True
        except OSError:
            time.sleep(0.2)
    return False


def _run_step(step: dict[str, Any]) -> dict[str, Any]:
    argv = list(step["argv"])
    if argv and argv[0] == "lrta-mav":
        argv = [sys.executable, "-m", "lrta_mav", *argv[1:]]
    t0 = time.monotonic()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=ROOT)
    err_lines: list[str] = []
    signalled = threading.Event()

    def read_err() -> None:
        assert proc.stderr is not None
        for line in proc.stderr:
            err_lines.append(line)
            if step["signal_on_line"] and step["signal_on_line"] in line and not signalled.is_set():
                signalled.set()
                threading.Timer(step["signal_delay_s"], lambda: proc.poll() is None and
                                proc.send_signal(step["signal_num"])).start()

    out_parts: list[str] = []

    def read_out() -> None:
        assert proc.stdout is not None
        out_parts.append(proc.stdout.read())

    readers = [threading.Thread(target=read_err, daemon=True), threading.Thread(target=read_out, daemon=True)]
    for r in readers:
        r.start()
    try:
        proc.wait(timeout=step["timeout_s"])
    except subprocess.TimeoutExpired:
        proc.kill()  # by its pid
        proc.wait()
    for r in readers:
        r.join(5.0)
    return {"argv": step["argv"], "returncode": proc.returncode, "stdout": "".join(out_parts),
            "stderr": "".join(err_lines), "signalled": signalled.is_set(), "duration_s": time.monotonic() - t0}


def _inside(req: dict[str, Any]) -> dict[str, Any]:
    subprocess.run(["ip", "link", "set", "lo", "up"], check=True)
    h = req["home"]
    cmd = [req["binary"], "--model", "plane", "--speedup", str(req["speedup"]), "--defaults", req["defaults"],
           "--home", f"{h[0]:.7f},{h[1]:.7f},{h[2]:.1f},{h[3]:.1f}", "-w"]
    t0 = time.monotonic()
    sitl = subprocess.Popen(cmd, cwd=req["workdir"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    try:
        if not _wait_tcp(SITL_PORTS[0], 60.0):
            raise RuntimeError("the SITL did not open TCP 5760 within 60 s")
        boot = time.monotonic() - t0
        steps = [_run_step(s) for s in req["steps"]]
    finally:
        try:
            os.killpg(sitl.pid, signal.SIGTERM)
            sitl.wait(timeout=10)
        except (ProcessLookupError, subprocess.TimeoutExpired):
            try:
                os.killpg(sitl.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            sitl.wait()
    return {"steps": steps, "sitl_command": " ".join(cmd), "boot_s": boot}


def main(argv: list[str]) -> int:
    if len(argv) != 3 or argv[0] != "--inside":
        print("usage: python -m tests.helpers.sitl --inside REQ.json RES.json", file=sys.stderr)
        return 2
    req = json.loads(Path(argv[1]).read_text())
    Path(argv[2]).write_text(json.dumps(_inside(req)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
