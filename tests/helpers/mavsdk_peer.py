"""MAVSDK (PyPI ``mavsdk>=4``, which ships MAVSDK's C++ library) as a real peer the project did not write.

* :class:`MavsdkVehicle`: MAVSDK's vehicle-side ``MissionRawServer`` in its own process (run this
  module as ``python -m tests.helpers.mavsdk_peer --listen URL``). It prints one JSON line per
  event (``ready``, ``incoming`` with MAVSDK's result and every item it stored, ``clear``), so a
  test knows exactly what the vehicle holds: MAVSDK's server keeps the items of every incoming
  transfer, complete or not (``_current_mission = items`` on any result).
* :func:`gcs_upload` / :func:`gcs_download`: MAVSDK's ground-station ``MissionRaw`` plugin.

Tests skip, saying why, when ``mavsdk`` is not installed.
"""

from __future__ import annotations

import argparse
import json
import os
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from lrta_mav.items import MissionItem

ROOT = Path(__file__).resolve().parents[2]


def have_mavsdk() -> bool:
    """True when the ``mavsdk`` package (with its C++ library) imports."""
    try:
        import mavsdk  # noqa: F401
    except Exception:  # noqa: BLE001 - any failure means: no MAVSDK here
        return False
    return True


def free_udp_port() -> int:
    """An unused UDP port on 127.0.0.1 (bound and released)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = int(s.getsockname()[1])
    s.close()
    return port


def _quiet() -> None:
    from mavsdk.logging import log_subscribe

    log_subscribe(lambda level, message, file, line: True)  # drop MAVSDK's console log


def _to_item(d: dict[str, Any]) -> MissionItem:
    return MissionItem(seq=d["seq"], command=d["command"], frame=d["frame"], param1=d["param1"], param2=d["param2"],
                       param3=d["param3"], param4=d["param4"], lat_deg=d["x"] / 1e7, lon_deg=d["y"] / 1e7,
                       alt_m=d["z"], current=d["current"], autocontinue=d["autocontinue"])


class MavsdkVehicle:
    """MAVSDK's MissionRawServer in a subprocess, listening on UDP 127.0.0.1 (see the module docstring).

    Attributes
    ----------
    port : int
        The UDP port the vehicle listens on (ground stations use ``udpout:127.0.0.1:PORT``).
    events : list of dict
        Every JSON event the vehicle printed, in order.
    """

    def __init__(self, port: int | None = None) -> None:
        self.port = port or free_udp_port()
        self.events: list[dict[str, Any]] = []
        self._lock = threading.Lock()
        env = dict(os.environ)
        env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
        self.proc = subprocess.Popen([sys.executable, "-m", "tests.helpers.mavsdk_peer", "--listen",
                                      f"udpin://127.0.0.1:{self.port}"], stdout=subprocess.PIPE,
                                     stderr=subprocess.DEVNULL, text=True, cwd=ROOT, env=env)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        self.wait_for(lambda e: e["event"] == "ready", 20.0)

    @property
    def url(self) -> str:
        """The URL a ground station connects with."""
        return f"udpout:127.0.0.1:{self.port}"

    def _read(self) -> None:
        assert self.proc.stdout is not None
        for line in self.proc.stdout:
            try:
                ev = json.loads(line)
            except ValueError:
                continue
            with self._lock:
                self.events.append(ev)

    def wait_for(self, pred: Any, timeout: float, start: int = 0) -> dict[str, Any]:
        """The first event from index ``start`` on satisfying ``pred`` (waits up to ``timeout`` [s])."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            with self._lock:
                for ev in self.events[start:]:
                    if pred(ev):
                        return ev
            if self.proc.poll() is not None:
                raise RuntimeError("the MAVSDK vehicle process ended")
            time.sleep(0.02)
        raise TimeoutError("the MAVSDK vehicle did not report the expected event")

    def held(self, settle_s: float = 0.5) -> tuple[MissionItem, ...]:
        """The mission MAVSDK's server holds now (its last incoming transfer, or nothing after a clear).

        Its events come through the vehicle process's stdout a moment after the transfer ended, so
        this first waits until no new event came for ``settle_s`` [s] (at most 10 s).
        """
        deadline = time.monotonic() + 10.0
        seen, quiet_since = -1, time.monotonic()
        while time.monotonic() < deadline:
            with self._lock:
                n = len(self.events)
            if n != seen:
                seen, quiet_since = n, time.monotonic()
            elif time.monotonic() - quiet_since >= settle_s:
                break
            time.sleep(0.02)
        with self._lock:
            for ev in reversed(self.events):
                if ev["event"] == "clear":
                    return ()
                if ev["event"] == "incoming":
                    return tuple(_to_item(d) for d in ev["items"])
        return ()

    def incoming(self) -> list[dict[str, Any]]:
        """Every incoming-transfer event so far."""
        with self._lock:
            return [e for e in self.events if e["event"] == "incoming"]

    def stop(self) -> None:
        """End the vehicle process (by its pid)."""
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait(timeout=10)

    def __enter__(self) -> MavsdkVehicle:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()


def _mavsdk_item(it: MissionItem) -> Any:
    from mavsdk.plugins.mission_raw.mission_raw import MissionItem as MI

    return MI(seq=it.seq, frame=it.frame, command=it.command, current=it.current, autocontinue=it.autocontinue,
              param1=it.param1, param2=it.param2, param3=it.param3, param4=it.param4, x=round(it.lat_deg * 1e7),
              y=round(it.lon_deg * 1e7), z=it.alt_m, mission_type=0)


def _gcs(url: str, timeout: float = 10.0) -> tuple[Any, Any]:
    from mavsdk import ComponentType, Configuration, Mavsdk

    _quiet()
    m = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    scheme, _, rest = url.partition(":")
    m.add_any_connection(url if rest.startswith("//") else f"{scheme}://{rest}")  # MAVSDK's spelling
    system = m.first_autopilot(timeout)
    if system is None:
        m.destroy()
        raise TimeoutError(f"MAVSDK's ground station found no autopilot on {url}")
    return m, system


def gcs_upload(url: str, items: Sequence[MissionItem]) -> None:
    """Upload ``items`` with MAVSDK's ground station (``MissionRaw.upload_mission``); raises on failure."""
    from mavsdk.plugins.mission_raw.mission_raw import MissionRaw

    m, system = _gcs(url)
    try:
        MissionRaw(system).upload_mission([_mavsdk_item(it) for it in items])
    finally:
        m.destroy()


def gcs_download(url: str) -> tuple[MissionItem, ...]:
    """Download the vehicle's mission with MAVSDK's ground station."""
    from mavsdk.plugins.mission_raw.mission_raw import MissionRaw

    m, system = _gcs(url)
    try:
        got = MissionRaw(system).download_mission()
    finally:
        m.destroy()
    return tuple(MissionItem(seq=g.seq, command=g.command, frame=g.frame, param1=g.param1, param2=g.param2,
                             param3=g.param3, param4=g.param4, lat_deg=g.x / 1e7, lon_deg=g.y / 1e7, alt_m=g.z,
                             current=g.current, autocontinue=g.autocontinue) for g in got)


def _vehicle_main(listen: str) -> None:
    from mavsdk import ComponentType, Configuration, Mavsdk
    from mavsdk.plugins.mission_raw_server.mission_raw_server import MissionRawServer

    _quiet()
    m = Mavsdk(Configuration.create_with_component_type(ComponentType.AUTOPILOT))
    m.add_any_connection(listen)
    server = MissionRawServer(m.server_component())
    out_lock = threading.Lock()

    def emit(obj: dict[str, Any]) -> None:
        with out_lock:
            sys.stdout.write(json.dumps(obj) + "\n")
            sys.stdout.flush()

    def incoming(result: Any, plan: Any, _ud: Any) -> None:
        items = [{"seq": i.seq, "frame": i.frame, "command": i.command, "current": i.current,
                  "autocontinue": i.autocontinue, "param1": i.param1, "param2": i.param2, "param3": i.param3,
                  "param4": i.param4, "x": i.x, "y": i.y, "z": i.z} for i in plan.mission_items]
        emit({"event": "incoming", "result": getattr(result, "name", str(result)), "items": items,
              "t": time.monotonic()})

    def cleared(*_a: Any) -> None:
        emit({"event": "clear", "t": time.monotonic()})

    server.subscribe_incoming_mission(incoming)
    server.subscribe_clear_all(cleared)
    emit({"event": "ready"})
    try:
        while True:
            time.sleep(0.5)
    except KeyboardInterrupt:
        pass


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--listen", required=True)
    _vehicle_main(ap.parse_args().listen)
