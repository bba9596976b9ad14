"""Connection URLs: the spellings users bring from pymavlink/MAVProxy and MAVSDK, checked at once.

Accepted (``HOST`` a name or address, ``PORT`` 1..65535):

==============================  ==========================================  =========================
form                            meaning                                     same as (pymavlink)
==============================  ==========================================  =========================
``udpin:HOST:PORT``             listen on UDP (the vehicle sends to us)     ``udpin:HOST:PORT``
``udp:HOST:PORT``               MAVProxy's name for ``udpin:``              ``udpin:HOST:PORT``
``udpout:HOST:PORT``            send to a vehicle listening on UDP          ``udpout:HOST:PORT``
``tcp:HOST:PORT``               connect to a TCP server (SITL 5760)         ``tcp:HOST:PORT``
``tcpin:HOST:PORT``             wait for the vehicle to connect             ``tcpin:HOST:PORT``
``udp://[HOST]:PORT``           MAVSDK: listen on UDP (``udp://:14540``)     ``udpin:HOST|0.0.0.0:PORT``
``udpin://HOST:PORT``           MAVSDK 2: listen on UDP                     ``udpin:HOST:PORT``
``udpout://HOST:PORT``          MAVSDK 2: send to HOST                      ``udpout:HOST:PORT``
``tcp://HOST:PORT``             MAVSDK: connect                              ``tcp:HOST:PORT``
``tcpout://HOST:PORT``          MAVSDK 2: connect                            ``tcp:HOST:PORT``
``tcpin://HOST:PORT``           MAVSDK 2: wait for a connection              ``tcpin:HOST:PORT``
``DEVICE``                      serial device (``--baud``)                  ``DEVICE``
``DEVICE,BAUD`` / ``DEVICE:BAUD`` serial with its baud rate (MAVProxy)      ``DEVICE`` at ``BAUD``
``serial://DEVICE[:BAUD]``      MAVSDK serial                               ``DEVICE`` at ``BAUD``
==============================  ==========================================  =========================

``DEVICE`` is a path under ``/dev/`` or ``COMn``. Anything else is refused before any socket is
opened, with this list (pymavlink would otherwise open an ordinary file as a telemetry log).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from lrta_mav.errors import InputError

ACCEPTED = ("udpin:HOST:PORT, udp:HOST:PORT, udpout:HOST:PORT, tcp:HOST:PORT, tcpin:HOST:PORT, "
            "MAVSDK's udp://[HOST]:PORT, udpin://, udpout://, tcp://, tcpout://, tcpin://, or a serial "
            "device /dev/ttyUSB0 (with a baud rate), /dev/ttyUSB0,57600, /dev/ttyUSB0:57600, COM3, serial:///dev/ttyUSB0:57600")

#: the baud rates a serial link may use [bit/s]
BAUD_RANGE = (50, 20_000_000)


@dataclass(frozen=True)
class LinkUrl:
    """A checked connection URL.

    Attributes
    ----------
    device : str
        What pymavlink's ``mavlink_connection`` is given (``udpin:0.0.0.0:14550``, ``/dev/ttyUSB0``).
    baud : int
        Serial baud rate [bit/s] (network links ignore it).
    kind : str
        ``udpin``, ``udpout``, ``tcp``, ``tcpin`` or ``serial``.
    given : str
        The URL as the user wrote it.
    """

    device: str
    baud: int
    kind: str
    given: str

    @property
    def is_serial(self) -> bool:
        return self.kind == "serial"


_HOSTPORT = re.compile(r"^(?P<host>\[[0-9A-Fa-f:.]+\]|[A-Za-z0-9_.\-]*):(?P<port>\d{1,5})$")


def _bad(url: str, why: str) -> InputError:
    return InputError(f"{why}; accepted forms: {ACCEPTED}", field="connection URL", value=url)


def _hostport(url: str, rest: str, *, allow_empty_host: bool, default_host: str = "0.0.0.0") -> tuple[str, int]:
    m = _HOSTPORT.match(rest)
    if not m:
        raise _bad(url, f"expected HOST:PORT after the scheme, got {rest!r}")
    host = m.group("host").strip("[]")
    port = int(m.group("port"))
    if not 1 <= port <= 65535:
        raise _bad(url, f"port {port} is outside 1..65535")
    if not host:
        if not allow_empty_host:
            raise _bad(url, "a host is needed")
        host = default_host
    return host, port


def _serial(url: str, dev: str, baud: int | None, default_baud: int) -> LinkUrl:
    if not (dev.startswith("/dev/") and len(dev) > 5) and not re.fullmatch(r"COM\d+", dev, flags=re.IGNORECASE):
        raise _bad(url, f"{dev!r} is not a serial device (a path under /dev/ or COMn)")
    b = default_baud if baud is None else baud
    if not BAUD_RANGE[0] <= b <= BAUD_RANGE[1]:
        raise _bad(url, f"baud rate {b} is outside {BAUD_RANGE[0]}..{BAUD_RANGE[1]}")
    return LinkUrl(dev, b, "serial", url)


def parse_url(url: str, *, baud: int = 57600) -> LinkUrl:
    """Check and normalise a connection URL (see the module docstring).

    Raises
    ------
    InputError
        (exit 2) naming the URL, what is wrong and the accepted forms.
    """
    u = url.strip()
    if not u:
        raise _bad(url, "empty connection URL")
    low = u.lower()
    schemes = {
        "udp://": ("udpin", True), "udpin://": ("udpin", True), "udpout://": ("udpout", False),
        "tcp://": ("tcp", False), "tcpout://": ("tcp", False), "tcpin://": ("tcpin", True),
    }
    for prefix, (kind, listen) in schemes.items():
        if low.startswith(prefix):
            host, port = _hostport(url, u[len(prefix):], allow_empty_host=listen)
            return LinkUrl(f"{kind}:{host}:{port}", baud, kind, url)
    if low.startswith("serial://"):
        rest = u[len("serial://"):]
        m = re.fullmatch(r"(?P<dev>.+?)(:(?P<baud>\d+))?", rest)
        assert m is not None
        return _serial(url, m.group("dev"), int(m.group("baud")) if m.group("baud") else None, baud)
    for prefix, kind, listen in (("udpin:", "udpin", True), ("udp:", "udpin", True), ("udpout:", "udpout", False),
                                 ("udpbcast:", "udpout", False), ("tcpin:", "tcpin", True), ("tcp:", "tcp", False)):
        if low.startswith(prefix):
            host, port = _hostport(url, u[len(prefix):], allow_empty_host=listen)
            return LinkUrl(f"{kind}:{host}:{port}", baud, kind, url)
    if "://" in u:
        raise _bad(url, f"unknown scheme {u.split('://', 1)[0]!r}")
    m = re.fullmatch(r"(?P<dev>/dev/[^,:]+|COM\d+)([,:](?P<baud>\d+))?", u, flags=re.IGNORECASE)
    if m:
        return _serial(url, m.group("dev"), int(m.group("baud")) if m.group("baud") else None, baud)
    raise _bad(url, "not a connection URL")
