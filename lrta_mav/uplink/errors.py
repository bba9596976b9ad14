"""Typed errors of the mission transfer, each carrying the step that failed and what the vehicle holds.

Like MAVSDK's ``MissionRawError(result, origin)``: :attr:`MissionError.result` is the
``MAV_MISSION_RESULT`` code the vehicle sent (``None`` when it sent none, e.g. on a timeout) and
:attr:`MissionError.step` names the protocol step (``"upload: MISSION_COUNT"``,
``"upload: item 5"``, ``"download: item 3"``, ``"verify"``, ...). :attr:`MissionError.vehicle`
is the vehicle's final state as far as the ground station knows it (one of :data:`VEHICLE_STATES`)
and :attr:`MissionError.history` the true sequence of what happened. Exit codes come from
:mod:`lrta_mav.errors` (their one home).
"""

from __future__ import annotations

from lrta_mav.errors import (
    EXIT_INTERRUPTED,
    EXIT_MIXED,
    EXIT_NO_LINK,
    EXIT_PARAMS,
    EXIT_TRANSFER,
    EXIT_VERIFY,
    LrtaMavError,
)
from lrta_mav.uplink.results import result_message

#: The vehicle's mission after an operation: never changed, the previous one restored and verified,
#: the new one complete and verified, the new one accepted but not read back (``--no-verify``), or
#: mixed / unknown.
UNCHANGED, RESTORED, NEW, NEW_UNVERIFIED, MIXED = "unchanged", "restored", "new", "new-unverified", "mixed"
VEHICLE_STATES = (UNCHANGED, RESTORED, NEW, NEW_UNVERIFIED, MIXED)

#: One sentence per state, for messages.
STATE_TEXT = {
    UNCHANGED: "the vehicle's mission was not changed",
    RESTORED: "the vehicle holds its previous mission again (restored and verified)",
    NEW: "the vehicle holds the new mission (complete and verified)",
    NEW_UNVERIFIED: "the vehicle accepted the new mission (not read back)",
    MIXED: "THE VEHICLE HOLDS A MIXED OR UNKNOWN MISSION - DO NOT FLY IT",
}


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

    exit_code = EXIT_TRANSFER

    def __init__(self, message: str, *, step: str, result: int | None = None) -> None:
        self.message = message
        self.step = step
        self.result = result
        #: Filled in by :func:`lrta_mav.uplink.upload_mission`: what happened afterwards, in words.
        self.note: str | None = None
        #: The vehicle's final state (see :data:`VEHICLE_STATES`); None = not an upload.
        self.vehicle: str | None = None
        #: What happened, in order (filled in by the uploader).
        self.history: list[str] = []
        #: Where the previous mission was saved (filled in by the uploader).
        self.backup_path: str | None = None
        super().__init__(message)

    @property
    def restored(self) -> bool:
        """The previous mission was restored and verified after this failure."""
        return self.vehicle == RESTORED

    @property
    def untouched(self) -> bool:
        """Nothing that changes the mission was sent."""
        return self.vehicle == UNCHANGED

    @property
    def previous_mission_kept(self) -> bool:
        """The vehicle holds the mission it had before (restored, or never changed)."""
        return self.vehicle in (RESTORED, UNCHANGED)

    def __str__(self) -> str:
        text = f"{self.step}: {self.message}"
        if self.note:
            text += f"; {self.note}"
        return text


class LinkError(MissionError):
    """The link could not be opened, or no autopilot HEARTBEAT arrived in time."""

    exit_code = EXIT_NO_LINK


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


class Interrupted(MissionError):
    """The operation was interrupted (Ctrl-C / SIGTERM, or :meth:`CancelToken.cancel`)."""

    exit_code = EXIT_INTERRUPTED


class VerificationError(MissionError):
    """The mission read back differs from the one sent.

    Attributes
    ----------
    diffs : list of str
        One line per differing field or item.
    """

    exit_code = EXIT_VERIFY

    def __init__(self, diffs: list[str] | tuple[str, ...]) -> None:
        self.diffs = list(diffs)
        shown = "; ".join(self.diffs[:5]) + (f"; ... ({len(self.diffs)} differences)" if len(self.diffs) > 5
                                             else "")
        super().__init__(f"read-back differs from the mission sent: {shown}", step="verify")


class ParameterError(MissionError):
    """The vehicle's guidance parameters would fly the mission wider than it was planned."""

    exit_code = EXIT_PARAMS


class MixedMissionError(MissionError):
    """The upload failed AND restoring the previous mission failed: the vehicle mission is mixed.

    Attributes
    ----------
    original : MissionError
        Why the upload failed.
    restore_error : MissionError
        Why the restore failed (or was aborted).
    backup_path : str or None
        Where the previous mission was saved.
    """

    exit_code = EXIT_MIXED

    def __init__(self, original: MissionError, restore_error: MissionError,
                 backup_path: str | None) -> None:
        self.original = original
        self.restore_error = restore_error
        where = f" The previous mission was saved to {backup_path}." if backup_path else ""
        super().__init__(
            "VEHICLE NOW HOLDS A MIXED OR UNKNOWN MISSION - DO NOT FLY IT. The upload failed "
            f"({original.step}: {original.message}) and restoring the previous mission failed too "
            f"({restore_error.step}: {restore_error.message}).{where} Re-upload a mission and verify it "
            "before flight.", step="restore", result=original.result)
        self.backup_path = backup_path
        self.vehicle = MIXED
