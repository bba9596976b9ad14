"""Typed errors of the mission transfer, each carrying the step that failed.

Like MAVSDK's ``MissionRawError(result, origin)``: :attr:`MissionError.result` is the
``MAV_MISSION_RESULT`` code the vehicle sent (``None`` when it sent none, e.g. on a timeout) and
:attr:`MissionError.step` names the protocol step (``"upload: MISSION_COUNT"``,
``"upload: item 5"``, ``"download: item 3"``, ``"verify"``, ...).

Exit codes (``lrta-mav upload/download/clear``), stable for scripts:

====  ==============================================================================
0     success (upload: sent, acknowledged and, unless ``--no-verify``, read back equal)
2     bad input (file, field, value)
4     no link: the connection could not be opened or no autopilot HEARTBEAT came;
      the vehicle was not touched
5     the transfer failed (rejected, timed out, protocol error); the vehicle holds the
      mission it had before (restored, or never changed)
6     the read-back differs from what was sent; the previous mission was restored
7     the vehicle holds a MIXED or unknown mission: the upload failed and restoring the
      previous one failed too. Do not fly it.
====  ==============================================================================
"""

from __future__ import annotations

from lrta_mav.errors import LrtaMavError
from lrta_mav.uplink.results import result_message


class MissionError(LrtaMavError):
    """A mission transfer failed.

    Parameters
    ----------
    message : str
        What went wrong.
    step : str
        The protocol step that failed.
    result : int, optional
        The ``MAV_MISSION_RESULT`` code the vehicle sent, if any.
    """

    exit_code = 5

    def __init__(self, message: str, *, step: str, result: int | None = None) -> None:
        self.message = message
        self.step = step
        self.result = result
        #: Filled in by :func:`lrta_mav.uplink.upload_mission`: what happened to the old mission.
        self.note: str | None = None
        #: True when the previous mission was restored after this failure.
        self.restored = False
        #: True when the failure came before anything was sent that changes the mission.
        self.untouched = False
        super().__init__(message)

    @property
    def previous_mission_kept(self) -> bool:
        """The vehicle holds the mission it had before (restored, or never changed)."""
        return self.restored or self.untouched

    def __str__(self) -> str:
        text = f"{self.step}: {self.message}"
        if self.note:
            text += f"; {self.note}"
        return text


class LinkError(MissionError):
    """The link could not be opened, or no autopilot HEARTBEAT arrived in time."""

    exit_code = 4


class MissionResultError(MissionError):
    """The vehicle answered with an error ``MISSION_ACK``; :attr:`result` holds its code."""

    def __init__(self, result: int, *, step: str, detail: str = "") -> None:
        msg = f"vehicle rejected the transfer: {result_message(result)}"
        if detail:
            msg += f" [{detail}]"
        super().__init__(msg, step=step, result=result)


class MissionTimeoutError(MissionError):
    """The vehicle stopped answering (all retries used)."""


class MissionProtocolError(MissionError):
    """The vehicle broke the protocol (early ACCEPTED, request out of range, endless repeats)."""


class VerificationError(MissionError):
    """The mission read back differs from the one sent.

    Attributes
    ----------
    diffs : list of str
        One line per differing field or item.
    """

    exit_code = 6

    def __init__(self, diffs: list[str]) -> None:
        self.diffs = diffs
        shown = "; ".join(diffs[:5]) + (f"; ... ({len(diffs)} differences)" if len(diffs) > 5 else "")
        super().__init__(f"read-back differs from the mission sent: {shown}", step="verify")


class MixedMissionError(MissionError):
    """The upload failed AND restoring the previous mission failed: the vehicle mission is mixed.

    Attributes
    ----------
    original : MissionError
        Why the upload failed.
    restore_error : MissionError
        Why the restore failed.
    backup_path : str or None
        Where the previous mission was saved.
    """

    exit_code = 7

    def __init__(self, original: MissionError, restore_error: MissionError,
                 backup_path: str | None) -> None:
        self.original = original
        self.restore_error = restore_error
        self.backup_path = backup_path
        where = f" It was saved to {backup_path}." if backup_path else ""
        super().__init__(
            "VEHICLE NOW HOLDS A MIXED OR UNKNOWN MISSION - DO NOT FLY IT. The upload failed "
            f"({original}) and restoring the previous mission failed too ({restore_error})."
            f"{where} Re-upload a mission and verify it before flight.",
            step="restore", result=original.result)
