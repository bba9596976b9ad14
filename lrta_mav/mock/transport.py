"""Byte transports for the vehicle side: UDP, TCP, a serial device, or a raw file descriptor.

URLs (the vehicle's point of view):

``udpin:HOST:PORT``
    Listen on UDP; answer every ground station heard from in the last :data:`PEER_TTL_S` seconds
    (so a flood from one sender never makes the vehicle deaf to another).
``udpout:HOST:PORT``
    Send to a ground station listening on UDP (``lrta-mav upload --connect udpin:...``).
``tcpin:HOST:PORT`` or ``tcp:HOST:PORT``
    Listen on TCP (like SITL's port 5760); one client at a time, a new one replaces the old.
``fd:N``
    An already open file descriptor, e.g. the master side of a pseudo-terminal; writes are
    paced at ``baud``.
anything else
    A serial device path, opened with pyserial at ``baud``.

PORT 0 binds an ephemeral port; :attr:`Transport.address` tells which.

:meth:`Transport.read_chunks` returns every chunk available, each with the peer it came from, so
that the vehicle parses each UDP datagram on its own (a corrupted datagram can never swallow the
next sender's messages) and reads a whole backlog at once (a flood cannot queue up seconds of work
in front of a legitimate ground station).
"""

from __future__ import annotations

import os
import select
import socket
import time
from typing import Any

#: A UDP ground station counts as present this long after its last datagram [s].
PEER_TTL_S = 10.0
#: Most datagrams read in one call.
MAX_BATCH = 4096


class Transport:
    """Abstract byte pipe with a bounded-time read."""

    address: tuple[str, int] | None = None
    #: True when each chunk is a whole datagram (parse each on its own).
    datagrams = False

    def read(self, timeout: float) -> bytes:
        """Bytes available within ``timeout`` [s] (``b""`` if none)."""
        raise NotImplementedError

    def read_chunks(self, timeout: float) -> list[tuple[Any, bytes]]:
        """Every chunk available within ``timeout`` [s], as ``(peer, data)`` pairs."""
        data = self.read(timeout)
        return [(None, data)] if data else []

    def write(self, data: bytes) -> None:
        """Send ``data`` (dropped silently if there is no peer yet)."""
        raise NotImplementedError

    def close(self) -> None:
        """Release the socket/device."""


def _hostport(rest: str) -> tuple[str, int]:
    host, _, port = rest.rpartition(":")
    if not host or not port.isdigit():
        raise ValueError(f"expected HOST:PORT, got {rest!r}")
    return host, int(port)


class UdpTransport(Transport):
    """UDP socket; ``listen`` binds and replies to every recent sender, otherwise sends to ``dest``."""

    datagrams = True

    def __init__(self, host: str, port: int, listen: bool) -> None:
        self.sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self.peers: dict[tuple[str, int], float] = {}
        self._fixed: tuple[str, int] | None = None
        if listen:
            self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
            self.sock.bind((host, port))
        else:
            self.sock.bind(("127.0.0.1" if host in ("127.0.0.1", "localhost") else "", 0))
            self._fixed = (host, port)
        self.sock.setblocking(False)
        self.address = self.sock.getsockname()[:2]
        self.listen = listen

    @property
    def peer(self) -> tuple[str, int] | None:
        """The fixed destination (``udpout``), or the most recent sender (``udpin``)."""
        if self._fixed is not None:
            return self._fixed
        return max(self.peers, key=lambda a: self.peers[a]) if self.peers else None

    def read_chunks(self, timeout: float) -> list[tuple[Any, bytes]]:
        r, _, _ = select.select([self.sock], [], [], max(timeout, 0.0))
        if not r:
            return []
        out: list[tuple[Any, bytes]] = []
        now = time.monotonic()
        while len(out) < MAX_BATCH:
            try:
                data, addr = self.sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                break
            if self.listen:
                self.peers[addr] = now
            out.append((addr, data))
        return out

    def read(self, timeout: float) -> bytes:
        return b"".join(d for _a, d in self.read_chunks(timeout))

    def write(self, data: bytes) -> None:
        if self._fixed is not None:
            dests = [self._fixed]
        else:
            now = time.monotonic()
            for a in [a for a, t in self.peers.items() if now - t > PEER_TTL_S]:
                del self.peers[a]
            dests = list(self.peers)
        for d in dests:
            try:
                self.sock.sendto(data, d)
            except OSError:
                pass  # peer gone (ICMP unreachable): a radio link would lose it too

    def close(self) -> None:
        self.sock.close()


class TcpServerTransport(Transport):
    """TCP listener; the newest client is the peer."""

    def __init__(self, host: str, port: int) -> None:
        self.server = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
        self.server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        self.server.bind((host, port))
        self.server.listen(4)
        self.address = self.server.getsockname()[:2]
        self.client: socket.socket | None = None

    def read(self, timeout: float) -> bytes:
        socks = [self.server] + ([self.client] if self.client else [])
        r, _, _ = select.select(socks, [], [], max(timeout, 0.0))
        out = b""
        if self.server in r:
            conn, _addr = self.server.accept()
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            if self.client:
                self.client.close()
            self.client = conn
            return b""
        if self.client is not None and self.client in r:
            try:
                out = self.client.recv(65536)
            except OSError:
                out = b""
            if not out:
                self.client.close()
                self.client = None
        return out

    def write(self, data: bytes) -> None:
        if self.client is None:
            return
        try:
            self.client.sendall(data)
        except OSError:
            self.client.close()
            self.client = None

    def close(self) -> None:
        if self.client:
            self.client.close()
        self.server.close()


class FdTransport(Transport):
    """A raw file descriptor (pseudo-terminal master, pipe). Not closed by :meth:`close`.

    With ``baud`` set, writes are paced like a UART at that rate (10 bits a byte), so a test
    over a pseudo-terminal sees serial-like throughput.
    """

    def __init__(self, fd: int, baud: int | None = None) -> None:
        self.fd = fd
        self.baud = baud
        self._free_at = 0.0
        os.set_blocking(fd, False)

    def read(self, timeout: float) -> bytes:
        r, _, _ = select.select([self.fd], [], [], max(timeout, 0.0))
        if not r:
            return b""
        try:
            return os.read(self.fd, 65536)
        except (BlockingIOError, OSError):
            return b""

    def write(self, data: bytes) -> None:
        view = memoryview(data)
        while view:
            try:
                n = os.write(self.fd, view)
            except BlockingIOError:
                select.select([], [self.fd], [], 0.05)
                continue
            except OSError:
                return
            view = view[n:]
        if self.baud:
            now = time.monotonic()
            self._free_at = max(self._free_at, now) + len(data) * 10.0 / self.baud
            if self._free_at > now:
                time.sleep(self._free_at - now)


class SerialTransport(Transport):
    """A serial device through pyserial."""

    def __init__(self, device: str, baud: int) -> None:
        import serial  # pyserial

        self.port: Any = serial.Serial(device, baudrate=baud, timeout=0, write_timeout=1.0)

    def read(self, timeout: float) -> bytes:
        r, _, _ = select.select([self.port.fileno()], [], [], max(timeout, 0.0))
        if not r:
            return b""
        return bytes(self.port.read(self.port.in_waiting or 1))

    def write(self, data: bytes) -> None:
        self.port.write(data)

    def close(self) -> None:
        self.port.close()


def open_transport(url: str, baud: int = 57600) -> Transport:
    """Open the vehicle-side transport named by ``url`` (see the module docstring).

    Raises
    ------
    ValueError
        For a malformed URL.
    OSError
        If the socket/device cannot be opened.
    """
    if url.startswith("udpin:"):
        return UdpTransport(*_hostport(url[6:]), listen=True)
    if url.startswith("udpout:"):
        return UdpTransport(*_hostport(url[7:]), listen=False)
    if url.startswith("tcpin:"):
        return TcpServerTransport(*_hostport(url[6:]))
    if url.startswith("tcp:"):
        return TcpServerTransport(*_hostport(url[4:]))
    if url.startswith("fd:"):
        return FdTransport(int(url[3:]), baud)
    if "," in url:
        dev, _, b = url.partition(",")
        return SerialTransport(dev, int(b))
    return SerialTransport(url, baud)
