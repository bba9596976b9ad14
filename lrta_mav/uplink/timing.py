"""Timeouts and retry counts of the ground-station side (injectable so tests run fast)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Timing:
    """How long to wait and how often to retry.

    Defaults follow the MAVLink mission-protocol page (1500 ms, 5 retries) and QGroundControl.

    Attributes
    ----------
    heartbeat_s : float
        Wait at most this long [s] for the autopilot's HEARTBEAT.
    gcs_heartbeat_s : float
        Period [s] of our own HEARTBEAT while the link is open.
    response_s : float
        Wait this long [s] for each answer (COUNT, request, item, ACK) before retrying.
    retries : int
        Retries after a timeout before giving up (the first try is not counted).
    max_repeats : int
        Give up when the vehicle requests the same upload item more than this many times.
    """

    heartbeat_s: float = 5.0
    gcs_heartbeat_s: float = 1.0
    response_s: float = 1.5
    retries: int = 5
    max_repeats: int = 10

    @classmethod
    def fast(cls, scale: float = 0.02, retries: int = 5) -> Timing:
        """Short timeouts for loopback tests (``scale`` times the defaults)."""
        return cls(heartbeat_s=max(5.0 * scale, 0.5), gcs_heartbeat_s=max(scale * 1.0, 0.05),
                   response_s=1.5 * scale, retries=retries, max_repeats=20)
