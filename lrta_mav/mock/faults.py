"""Fault injection for the mock autopilot.

* :data:`MOCKLINK_MODES`: every mission failure mode of QGroundControl's MockLink
  (``MockLinkMissionItemHandler::FailureMode_t``), snake-cased: ``read_*`` act on downloads,
  ``write_*`` on uploads. "incorrect sequence" means: on upload, request an item outside the
  mission (seq = count); on download, answer with the item after the one requested.
* ``nack``: answer with ``MISSION_ACK(nack)`` at the ``MISSION_COUNT`` (``nack_at="count"``),
  instead of the request for item k (``nack_at=k``) or as the final ACK (``nack_at="final"``).
  ArduPilot carries on after ``INVALID_SEQUENCE`` (13): it re-requests after its re-request
  interval, as recorded.
* ``capacity``: at most that many items; a larger ``MISSION_COUNT`` gets ``NO_SPACE``.
* ``silent_after``: after that many upload items were received the vehicle goes completely
  silent (no answers, no HEARTBEAT); 0 = silent from the start.
* ``ignore_items_from``: upload items with seq >= this are ignored as if lost (the vehicle
  keeps re-requesting, then aborts like a vehicle whose ground station went quiet).
* ``uplink`` (ground -> vehicle) and ``downlink`` (vehicle -> ground) :class:`LinkFaults`:
  seeded random loss, duplication, reordering and delay of whole MAVLink messages.

Mode and NACK faults act on the first ``transfers`` matching transfers (0 = all), so that a
test can see the uploader's restore succeed after a failed upload.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

MOCKLINK_MODES = (
    "read_request_list_no_response",
    "read_request0_no_response",
    "read_request1_no_response",
    "read_request0_incorrect_sequence",
    "read_request1_incorrect_sequence",
    "read_request0_error_ack",
    "read_request1_error_ack",
    "write_count_no_response",
    "write_count_first_response",
    "write_request1_no_response",
    "write_request0_incorrect_sequence",
    "write_request1_incorrect_sequence",
    "write_request0_error_ack",
    "write_request1_error_ack",
    "write_final_ack_no_response",
    "write_final_ack_error_ack",
    "write_final_ack_missing_requests",
)


@dataclass(frozen=True)
class LinkFaults:
    """Random faults of one direction, each a probability per message (delay: max seconds).

    Attributes
    ----------
    loss : float
        Probability that a message is dropped.
    duplicate : float
        Probability that a message is delivered twice.
    reorder : float
        Probability that a message is held back and delivered after the next one.
    delay_s : float
        Each message is delayed by a uniform random time in ``[0, delay_s]`` [s].
    """

    loss: float = 0.0
    duplicate: float = 0.0
    reorder: float = 0.0
    delay_s: float = 0.0

    @property
    def active(self) -> bool:
        """True if any fault is switched on."""
        return bool(self.loss or self.duplicate or self.reorder or self.delay_s)


@dataclass(frozen=True)
class Faults:
    """Everything that can go wrong on the vehicle side (see the module docstring)."""

    mode: str | None = None
    nack: int | None = None
    nack_at: int | str = "count"
    transfers: int = 1
    capacity: int | None = None
    silent_after: int | None = None
    ignore_items_from: int | None = None
    uplink: LinkFaults = field(default_factory=LinkFaults)
    downlink: LinkFaults = field(default_factory=LinkFaults)
    seed: int = 0

    def __post_init__(self) -> None:
        if self.mode is not None and self.mode not in MOCKLINK_MODES:
            raise ValueError(f"unknown fault mode {self.mode!r}; one of: {', '.join(MOCKLINK_MODES)}")
        if self.nack is not None and not 0 <= self.nack <= 15:
            raise ValueError(f"nack must be a MAV_MISSION_RESULT code 0..15, got {self.nack}")
        if isinstance(self.nack_at, str) and self.nack_at not in ("count", "final"):
            raise ValueError(f"nack_at must be 'count', 'final' or an item index, got {self.nack_at!r}")
        for d in (self.uplink, self.downlink):
            for p in (d.loss, d.duplicate, d.reorder):
                if not 0.0 <= p <= 1.0:
                    raise ValueError(f"probabilities must be in 0..1, got {p}")


def parse_fault(spec: str, base: Faults | None = None) -> Faults:
    """Add one ``--fault`` word to ``base``.

    Forms: a MockLink mode name (``write_request1_error_ack``), ``nack=CODE[@count|@final|@SEQ]``,
    ``capacity=N``, ``silent_after=N``, ``transfers=N``, ``seed=N``, and
    ``loss|duplicate|reorder|delay=X`` optionally prefixed ``up.`` or ``down.`` (no prefix: both
    directions), e.g. ``loss=0.2``, ``down.delay=0.05``.

    Raises
    ------
    ValueError
        For an unknown word or a bad value.
    """
    f = base or Faults()
    if "=" not in spec:
        return replace(f, mode=spec)
    key, _, val = spec.partition("=")
    try:
        if key == "nack":
            code, _, at = val.partition("@")
            at_v: int | str = "count" if not at else (int(at) if at.isdigit() else at)
            return replace(f, nack=int(code), nack_at=at_v)
        if key in ("capacity", "silent_after", "transfers", "seed", "ignore_items_from"):
            kw: dict[str, Any] = {key: int(val)}
            return replace(f, **kw)
        direction, _, name = key.rpartition(".")
        attr = {"loss": "loss", "duplicate": "duplicate", "reorder": "reorder",
                "delay": "delay_s"}.get(name)
        if attr is None or direction not in ("", "up", "down"):
            raise ValueError(f"unknown fault {spec!r}")
        x = float(val)
        if direction in ("", "up"):
            f = replace(f, uplink=replace(f.uplink, **{attr: x}))
        if direction in ("", "down"):
            f = replace(f, downlink=replace(f.downlink, **{attr: x}))
        return f
    except ValueError as exc:
        raise ValueError(f"bad fault {spec!r}: {exc}") from None
