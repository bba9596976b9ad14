"""Fly a mission on the real ArduPlane SITL, inside a private network namespace (loopback only).

Used by the SITL flight tests (``tests/sitl/``, marker ``sitl``) and by
``benchmarks/sitl_flights.py``. :func:`fly_sitl` runs on the project's one SITL harness,
:func:`tests.helpers.sitl.run_with_sitl` (binary lookup, ``unshare -n``, the SITL started with
its home at the mission's home and heading and ended by its process group); its one step is this
module run as a script (``--fly REQ.json RES.json``), which sets the autopilot parameters and the
wind (PARAM_SET, read back), uploads the mission with lrta-mav's uploader, arms in AUTO and
records the telemetry into a ``.tlog`` until the last item has been current for ``tail_s`` of
autopilot time.
"""

from __future__ import annotations

import json
import shutil
import struct
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from tests.helpers.sitl import Step, run_with_sitl, sitl_binary, skip_reason

__all__ = ["fly_sitl", "sitl_binary", "skip_reason"]


# ----------------------------------------------------------------------------- inside the namespace
def _fly(req: dict[str, Any]) -> dict[str, Any]:
    """Run one flight on the SITL the harness started (TCP 5760 in this namespace); the result dict."""
    from pymavlink import mavutil

    from lrta_mav.formats.reader import mission_from_wpl_rows
    from lrta_mav.items import MissionItem
    from lrta_mav.uplink import upload_mission

    out: dict[str, Any] = {}
    records: list[bytes] = []
    try:
        conn = None
        for _ in range(60):
            try:
                conn = mavutil.mavlink_connection("tcp:127.0.0.1:5760", source_system=255, source_component=190,
                                                  autoreconnect=False)
                break
            except OSError:
                time.sleep(0.5)
        if conn is None:
            raise RuntimeError("no SITL connection")
        conn.wait_heartbeat(timeout=60)

        def pump(timeout: float = 0.1) -> Any:
            m = conn.recv_match(blocking=True, timeout=timeout)
            if m is not None and m.get_type() != "BAD_DATA":
                records.append(struct.pack(">Q", int(time.time() * 1e6)) + bytes(m.get_msgbuf()))
            return m

        def heartbeat() -> None:
            conn.mav.heartbeat_send(6, 8, 0, 0, 0)

        # parameters
        got: dict[str, float] = {}
        for name, value in req["params"].items():
            for _try in range(5):
                conn.mav.param_set_send(conn.target_system, conn.target_component, name.encode(), float(value),
                                        mavutil.mavlink.MAV_PARAM_TYPE_REAL32)
                t_end = time.monotonic() + 2.0
                while time.monotonic() < t_end:
                    m = pump()
                    if m is not None and m.get_type() == "PARAM_VALUE" and m.param_id == name:
                        got[name] = float(m.param_value)
                        break
                if name in got:
                    break
        out["params_read_back"] = got
        for msg_id in (33, 30, 42, 62, 74, 168, 24):
            conn.mav.command_long_send(conn.target_system, conn.target_component, 511, 0, msg_id, 100000,
                                       0, 0, 0, 0, 0)
        items = [MissionItem(**it) for it in req["items"]]
        rep = None
        for _try in range(5):
            try:
                # QGC WPL rows (home row at seq 0) as the reader gives them: home split off
                rep = upload_mission(conn, mission_from_wpl_rows(tuple(items), "sitl flight"), verify=True,
                                     restore=False)
                break
            except Exception as exc:  # noqa: BLE001 - the SITL may refuse right after boot
                out.setdefault("upload_errors", []).append(str(exc))
                for _ in range(20):
                    pump()
        out["upload_verified"] = bool(rep is not None and rep.verified)
        # arm in AUTO once GPS and EKF are ready
        armed = False
        t_arm = time.monotonic() + 240.0
        last_try = 0.0
        while not armed and time.monotonic() < t_arm:
            m = pump()
            if time.monotonic() - last_try > 2.0:
                last_try = time.monotonic()
                heartbeat()
                conn.mav.command_long_send(conn.target_system, conn.target_component, 176, 0, 1, 10,
                                           0, 0, 0, 0, 0)
                conn.mav.command_long_send(conn.target_system, conn.target_component, 400, 0, 1, 0,
                                           0, 0, 0, 0, 0)
            if m is not None and m.get_type() == "HEARTBEAT" and m.get_srcSystem() == conn.target_system \
                    and m.base_mode & 128 and m.custom_mode == 10:
                armed = True
        out["armed"] = armed
        if not armed:
            raise RuntimeError("SITL did not arm in AUTO")
        end_seq = int(req["end_seq"])
        t_end_wall = time.monotonic() + float(req["max_wall_s"])
        boot_end: float | None = None
        last_hb = 0.0
        while time.monotonic() < t_end_wall:
            m = pump()
            if time.monotonic() - last_hb > 1.0:
                last_hb = time.monotonic()
                heartbeat()
            if m is None:
                continue
            if m.get_type() == "MISSION_CURRENT" and m.seq >= end_seq and boot_end is None:
                boot_end = -1.0
            if boot_end is not None and m.get_type() == "GLOBAL_POSITION_INT":
                if boot_end < 0:
                    boot_end = m.time_boot_ms / 1000.0
                elif m.time_boot_ms / 1000.0 - boot_end >= float(req["tail_s"]):
                    break
        out["completed"] = boot_end is not None
    finally:
        Path(req["tlog"]).write_bytes(b"".join(records))
    return out


# ------------------------------------------------------------------------------------------ outside
def fly_sitl(items: list[Any], params: dict[str, float], home: tuple[float, float, float, float],
             tlog: Path, end_seq: int, speedup: float, tail_s: float = 40.0, max_wall_s: float = 900.0
             ) -> dict[str, Any]:
    """Fly ``items`` on the SITL (in ``unshare -n``, :func:`tests.helpers.sitl.run_with_sitl`), write
    the tlog; return the provenance (SITL command line, parameters read back, upload, arm, completion).

    Raises
    ------
    RuntimeError
        No SITL here (:func:`tests.helpers.sitl.skip_reason`), or the flight failed.
    """
    work = Path(tempfile.mkdtemp(prefix="sitl_flight_"))
    try:
        req = {"params": params, "tlog": str(Path(tlog).resolve()), "end_seq": end_seq, "tail_s": tail_s,
               "max_wall_s": max_wall_s, "items": [it.__dict__ for it in items]}
        reqf, resf = work / "req.json", work / "res.json"
        reqf.write_text(json.dumps(req))
        run = run_with_sitl([Step([sys.executable, "-m", "tests.helpers.sitl_flight", "--fly", str(reqf), str(resf)],
                                  timeout_s=max_wall_s + 300.0)], speedup=speedup, home=home,
                            timeout_s=max_wall_s + 400.0)
        step = run.steps[0]
        if step.returncode != 0 or not resf.exists():
            raise RuntimeError(f"SITL flight failed (exit {step.returncode}): {step.stderr[-2000:]}")
        res = dict(json.loads(resf.read_text()))
        res["command"] = run.sitl_command
        res["boot_s"] = round(run.boot_s, 1)
        return res
    finally:
        shutil.rmtree(work, ignore_errors=True)


def main(argv: list[str]) -> int:
    if len(argv) != 3 or argv[0] != "--fly":
        print("usage: python -m tests.helpers.sitl_flight --fly REQ.json RES.json", file=sys.stderr)
        return 2
    req = json.loads(Path(argv[1]).read_text())
    Path(argv[2]).write_text(json.dumps(_fly(req)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
