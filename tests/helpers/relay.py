"""A small loopback UDP relay between a ground station and a vehicle: seeded loss, fixed delay, and a
count of the MAVLink messages that passed each way (so a test can act at a known protocol phase).

    vehicle listens on 127.0.0.1:V (udpin)      relay listens on 127.0.0.1:R
    ground station -> udpout:127.0.0.1:R  --->  relay  --->  127.0.0.1:V

Used by the lossy-link tests and by ``benchmarks/lossy_link.py``. Loopback only.
"""

from __future__ import annotations

import heapq
import itertools
import random
import select
import socket
import threading
import time
from collections import Counter
from collections.abc import Callable
from typing import Any

from pymavlink.dialects.v20 import ardupilotmega as mavlink


class UdpRelay:
    """Relay datagrams between a ground station and a vehicle on 127.0.0.1.

    Parameters
    ----------
    vehicle_port : int
        The vehicle's UDP port (it listens there).
    loss_up, loss_down : float
        Probability that a datagram ground->vehicle / vehicle->ground is dropped.
    delay_s : float
        Every datagram is held this long [s] each way.
    seed : int
        Seed of the loss decisions.
    drop : callable, optional
        ``drop(direction, messages) -> bool``: drop this datagram (its parsed MAVLink messages), on
        top of the random loss; for deterministic losses.
    reply : callable, optional
        ``reply(direction, messages) -> list[bytes]``: datagrams delivered back to the sender of this
        one (after it passed), as if from the other side; for a message the other side had sent a
        moment before.
    """

    def __init__(self, vehicle_port: int, *, loss_up: float = 0.0, loss_down: float = 0.0, delay_s: float = 0.0,
                 seed: int = 0, drop: Callable[[str, list[Any]], bool] | None = None,
                 reply: Callable[[str, list[Any]], list[bytes]] | None = None) -> None:
        self._drop = drop
        self._reply = reply
        self.vehicle = ("127.0.0.1", vehicle_port)
        self.loss_up, self.loss_down, self.delay_s = loss_up, loss_down, delay_s
        self._rng = random.Random(seed)
        self.gcs_sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.gcs_sock.bind(("127.0.0.1", 0))
        self.veh_sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.veh_sock.bind(("127.0.0.1", 0))
        self.port = int(self.gcs_sock.getsockname()[1])
        self._gcs_addr: tuple[str, int] | None = None
        self._queue: list[tuple[float, int, socket.socket, bytes, Any]] = []
        self._n = itertools.count()
        self._lock = threading.Lock()
        #: messages that reached the other side, by (direction "up"/"down", MAVLink type)
        self.passed: Counter[tuple[str, str]] = Counter()
        #: messages dropped, by direction
        self.dropped: Counter[str] = Counter()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="udp-relay", daemon=True)
        self._thread.start()

    @property
    def url(self) -> str:
        """What the ground station connects with."""
        return f"udpout:127.0.0.1:{self.port}"

    def count(self, direction: str, mtype: str) -> int:
        """Messages of ``mtype`` that passed ``direction`` (``up`` = to the vehicle)."""
        with self._lock:
            return self.passed[(direction, mtype)]

    def _messages(self, data: bytes) -> list[Any]:
        parser = mavlink.MAVLink(None)
        parser.robust_parsing = True
        try:
            return [m for m in parser.parse_buffer(data) or [] if not isinstance(m, mavlink.MAVLink_bad_data)]
        except Exception:  # noqa: BLE001 - counting only
            return []

    def _types(self, data: bytes) -> list[str]:
        return [m.get_type() for m in self._messages(data)]

    def _forward(self, direction: str, data: bytes) -> None:
        loss = self.loss_up if direction == "up" else self.loss_down
        if self._rng.random() < loss or (self._drop is not None and self._drop(direction, self._messages(data))):
            with self._lock:
                self.dropped[direction] += 1
            return
        if direction == "up":
            sock, dest = self.veh_sock, self.vehicle
        else:
            sock, dest = self.gcs_sock, self._gcs_addr
        if dest is None:
            return
        msgs = self._messages(data)
        with self._lock:
            for m in msgs:
                self.passed[(direction, m.get_type())] += 1
        heapq.heappush(self._queue, (time.monotonic() + self.delay_s, next(self._n), sock, data, dest))
        if self._reply is not None:
            back = (self.gcs_sock, self._gcs_addr) if direction == "up" else (self.veh_sock, self.vehicle)
            for extra in self._reply(direction, msgs):
                if back[1] is not None:
                    heapq.heappush(self._queue, (time.monotonic() + self.delay_s, next(self._n), back[0], extra,
                                                 back[1]))

    def _run(self) -> None:
        while not self._stop.is_set():
            now = time.monotonic()
            while self._queue and self._queue[0][0] <= now:
                _t, _n, sock, data, dest = heapq.heappop(self._queue)
                try:
                    sock.sendto(data, dest)
                except OSError:
                    pass
            wait = 0.02 if not self._queue else max(0.0, min(0.02, self._queue[0][0] - now))
            r, _, _ = select.select([self.gcs_sock, self.veh_sock], [], [], wait)
            for s in r:
                try:
                    data, addr = s.recvfrom(65536)
                except OSError:
                    continue
                if s is self.gcs_sock:
                    self._gcs_addr = addr
                    self._forward("up", data)
                else:
                    self._forward("down", data)

    def close(self) -> None:
        """Stop the relay thread and close its sockets."""
        self._stop.set()
        self._thread.join(5.0)
        self.gcs_sock.close()
        self.veh_sock.close()

    def __enter__(self) -> UdpRelay:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
