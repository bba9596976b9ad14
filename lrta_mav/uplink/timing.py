"""Timeouts and retries of the ground-station side, adapting to the measured round-trip time.

Why adaptive: a fixed 1.5 s re-request (the MAVLink default) is far slower than some vehicles'
own timers -- MAVSDK's vehicle-side mission server gives up 2.5 s after its last request
(0.5 s x 5) -- so on a lossy link a few lost messages in a row end the transfer. lrta-mav measures
the round-trip time of every unambiguous exchange (request -> item, MISSION_COUNT -> first request,
item -> next request; never of a retried one, Karn's rule) and uses the TCP retransmission rule
(RFC 6298): ``timeout = SRTT + 4 RTTVAR``, clamped to ``[min_response_s, response_s]``. On a
loopback or a good radio link that is the lower bound (0.1 s by default); on a slow serial link it
grows towards the upper bound (1.5 s, the MAVLink default). Before the first sample the timeout
is :attr:`Timing.initial_response_s`.

A transfer step gives up only when BOTH ``retries`` timeouts in a row have passed AND
``patience_s`` seconds went by without progress, so a short adaptive timeout does not make it give
up early. A transfer the vehicle itself gave up (it stopped requesting upload items, or stopped
answering download requests) is restarted from ``MISSION_COUNT`` / ``MISSION_REQUEST_LIST``, at
most ``upload_attempts`` times in all. Why 10: MAVSDK's server drops a transfer after 5 failed
exchanges of one item; at 20 % loss each way an exchange fails with p = 0.36, so one 100-item
attempt fails with p = 1 - (1 - 0.36^5)^100 = 0.45, and 10 attempts all fail with p = 0.45^10 =
0.03 % (5 attempts: 1.9 %, per transfer phase). A dead link is not retried that way: with no
answer at all the step fails after ``patience_s``.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Timing:
    """How long to wait and how often to retry.

    Attributes
    ----------
    heartbeat_s : float
        Wait at most this long [s] for the autopilot's HEARTBEAT.
    discovery_s : float
        After the first vehicle HEARTBEAT, listen this long [s] for other vehicles on the link.
    gcs_heartbeat_s : float
        Period [s] of our own HEARTBEAT while the link is open.
    response_s : float
        Upper bound of the adaptive per-message timeout [s] (the MAVLink default 1.5 s).
    min_response_s : float
        Lower bound of the adaptive timeout [s].
    initial_response_s : float
        Timeout before the first round-trip sample [s].
    retries : int
        Timeouts in a row before a step may give up (the first try is not counted).
    patience_s : float
        ... and at least this long [s] without progress.
    max_repeats : int
        Give up when the vehicle requests the same upload item more than this many times.
    upload_attempts : int
        Attempts in all of one upload or download the vehicle gave up part-way (it is sent
        MISSION_COUNT / MISSION_REQUEST_LIST again).
    final_ack_timeouts : int
        Timeouts to wait for the final MISSION_ACK after the last item; then the read-back decides.
    settle_quiet_s : float
        After cancelling a transfer, the vehicle counts as settled once it was quiet this long [s].
    settle_max_s : float
        Wait at most this long [s] for the vehicle to settle.
    item_resends : int
        After a timeout, an upload item may be sent again this many times without a new request
        (only to vehicles that check the seq of every item).
    no_space_retry_s : float
        After ``MAV_MISSION_NO_SPACE`` at ``MISSION_COUNT``, wait this long [s] and try once more
        (right after boot ArduPilot was seen to refuse once and accept a moment later).
    """

    heartbeat_s: float = 5.0
    discovery_s: float = 1.2
    gcs_heartbeat_s: float = 1.0
    response_s: float = 1.5
    min_response_s: float = 0.1
    initial_response_s: float = 1.0
    retries: int = 5
    patience_s: float = 5.0
    max_repeats: int = 50
    upload_attempts: int = 10
    final_ack_timeouts: int = 3
    settle_quiet_s: float = 1.5
    settle_max_s: float = 10.0
    item_resends: int = 2
    no_space_retry_s: float = 3.0

    @classmethod
    def fast(cls, scale: float = 0.02, retries: int = 5) -> Timing:
        """Short timeouts for loopback tests (``scale`` times the defaults, fixed timeout)."""
        r = 1.5 * scale
        return cls(heartbeat_s=max(5.0 * scale, 0.5), discovery_s=max(1.2 * scale, 0.05),
                   gcs_heartbeat_s=max(scale * 1.0, 0.05), response_s=r, min_response_s=r,
                   initial_response_s=r, retries=retries, patience_s=r * retries, max_repeats=20,
                   upload_attempts=1, settle_quiet_s=max(1.5 * scale, 0.05), settle_max_s=max(10 * scale, 0.5),
                   no_space_retry_s=max(3.0 * scale, 0.05))


@dataclass
class RttEstimator:
    """Smoothed round-trip time and the retransmission timeout derived from it (RFC 6298).

    Attributes
    ----------
    timing : Timing
        Bounds.
    srtt, rttvar : float or None
        Smoothed RTT and its variation [s] (None before the first sample).
    samples : int
        Samples taken.
    """

    timing: Timing
    srtt: float | None = None
    rttvar: float | None = None
    samples: int = 0
    max_rtt: float = field(default=0.0)

    def sample(self, rtt_s: float) -> None:
        """Add one measured round-trip time [s]."""
        rtt_s = max(rtt_s, 0.0)
        self.samples += 1
        self.max_rtt = max(self.max_rtt, rtt_s)
        if self.srtt is None or self.rttvar is None:
            self.srtt, self.rttvar = rtt_s, rtt_s / 2.0
            return
        self.rttvar = 0.75 * self.rttvar + 0.25 * abs(self.srtt - rtt_s)
        self.srtt = 0.875 * self.srtt + 0.125 * rtt_s

    @property
    def timeout_s(self) -> float:
        """The per-message timeout now [s]."""
        t = self.timing
        if self.srtt is None or self.rttvar is None:
            raw = t.initial_response_s
        else:
            raw = self.srtt + 4.0 * self.rttvar
        return min(max(raw, t.min_response_s), t.response_s)
