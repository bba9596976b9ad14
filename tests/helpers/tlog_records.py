"""A tlog's records (8-byte big-endian timestamp [us] + one MAVLink 2 frame), split and joined
again, for tests that drop, reorder or restamp messages of a recorded log."""

from __future__ import annotations

import struct


def records(raw: bytes) -> list[tuple[int, bytes]]:
    """Split tlog bytes into ``(timestamp, frame)`` records (MAVLink 2 frames only)."""
    out = []
    i = 0
    while i < len(raw):
        (t,) = struct.unpack(">Q", raw[i:i + 8])
        n = raw[i + 9]
        flen = 12 + n + (13 if raw[i + 10] & 1 else 0)
        out.append((t, raw[i + 8:i + 8 + flen]))
        i += 8 + flen
    return out


def join(recs: list[tuple[int, bytes]]) -> bytes:
    """The tlog bytes of ``recs``."""
    return b"".join(struct.pack(">Q", t) + f for t, f in recs)


def msgid(frame: bytes) -> int:
    """The message id of a MAVLink 2 frame."""
    return frame[7] | frame[8] << 8 | frame[9] << 16
