"""The project's exception hierarchy and its exit codes (the one home of both).

Every error meant for a user derives from :class:`LrtaMavError`; the command line prints its
message on one line and exits with :attr:`LrtaMavError.exit_code`, never with a traceback.
The exit codes are stable for scripts; :data:`EXIT_CODES` lists them with their meaning and
:func:`exit_codes_help` renders that table for ``--help``.
"""

from __future__ import annotations

from typing import Any

#: Success.
EXIT_OK = 0
#: An unexpected internal error (a bug; reported with a one-line message).
EXIT_INTERNAL = 1
#: Bad input: a file, a field in it, a value or a command-line option (named in the message).
EXIT_INPUT = 2
#: The planner found no feasible path within its limits.
EXIT_PLANNING = 3
#: No link: the connection could not be opened or no autopilot HEARTBEAT came; vehicle untouched.
EXIT_NO_LINK = 4
#: A mission transfer failed; the vehicle holds its previous mission (restored and verified, or
#: never changed).
EXIT_TRANSFER = 5
#: The read-back differed from what was sent; the previous mission was restored and verified.
EXIT_VERIFY = 6
#: The vehicle holds a MIXED or unknown mission (the upload and the restore failed): do not fly it.
EXIT_MIXED = 7
#: ``lrta-mav replay``: the log was read and scored, but the mission was not achieved (a target
#: not seen inside the planned window, or a path waypoint not reached).
EXIT_MISSION_NOT_ACHIEVED = 8
#: The vehicle's guidance parameters would fly the mission wider than it was planned (upload refused).
EXIT_PARAMS = 9
#: Interrupted (Ctrl-C / SIGTERM); an interrupted upload restores the previous mission first.
EXIT_INTERRUPTED = 130

#: code -> meaning, in the order ``--help`` lists them.
EXIT_CODES: dict[int, str] = {
    EXIT_OK: "success (upload: acknowledged and read back equal, unless verification was switched off)",
    EXIT_INTERNAL: "internal error (a bug: please report it with the message)",
    EXIT_INPUT: "bad input (file, field and value named)",
    EXIT_PLANNING: "no feasible path within the planner's limits",
    EXIT_NO_LINK: "no link: cannot open the connection or no autopilot HEARTBEAT; vehicle untouched",
    EXIT_TRANSFER: "transfer failed (rejected, timed out, protocol error); the vehicle holds its previous "
                   "mission (restored and verified, or never changed)",
    EXIT_VERIFY: "read-back differs from what was sent; the previous mission was restored and verified",
    EXIT_MIXED: "the vehicle holds a MIXED or unknown mission (upload and restore failed): do not fly it",
    EXIT_MISSION_NOT_ACHIEVED: "replay: the log was scored but the mission was not achieved (a target not seen "
                               "in the planned window, or a path waypoint not reached)",
    EXIT_PARAMS: "the vehicle's guidance parameters would fly wider than planned; nothing was uploaded",
    EXIT_INTERRUPTED: "interrupted; an interrupted upload restores the previous mission first (the "
                      "message says what the vehicle holds)",
}


def exit_codes_help(codes: tuple[int, ...] | None = None) -> str:
    """The exit-code table as ``--help`` text (all codes, or only ``codes``)."""
    lines = ["exit codes:"]
    for code, text in EXIT_CODES.items():
        if codes is None or code in codes:
            lines.append(f"  {code:<4}{text}")
    return "\n".join(lines)


class LrtaMavError(Exception):
    """Base of all errors the command line reports as one clear line."""

    exit_code: int = EXIT_INTERNAL


class InputError(LrtaMavError, ValueError):
    """Bad user input: a file, a field in it, or a value.

    Parameters
    ----------
    message : str
        What is wrong, in words.
    source : str, optional
        The file (path as the user gave it) the bad value came from.
    field : str, optional
        The field path inside the file, dotted (``start.heading``, ``targets[2].lat``).
    value : Any, optional
        The offending value (shown with ``repr``).
    """

    exit_code = EXIT_INPUT

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None,
                 value: Any = ..., ) -> None:
        self.message = message
        self.source = source
        self.field = field
        self.value = value
        super().__init__(self._format())

    def _format(self) -> str:
        where = []
        if self.source:
            where.append(str(self.source))
        if self.field:
            where.append(f"field '{self.field}'")
        prefix = ": ".join(where)
        text = f"{prefix}: {self.message}" if prefix else self.message
        if self.value is not ...:
            text += f" (got {_short_repr(self.value)})"
        return text


#: Longest ``repr`` of an offending value put into a message [characters].
MAX_VALUE_REPR = 160


def _short_repr(value: Any) -> str:
    """``repr(value)``, cut to about :data:`MAX_VALUE_REPR` characters (a value can be megabytes long)."""
    if isinstance(value, (str, bytes)) and len(value) > MAX_VALUE_REPR:
        return f"{value[: MAX_VALUE_REPR - 40]!r}... ({len(value)} characters)"
    if isinstance(value, (list, tuple, dict)) and len(value) > MAX_VALUE_REPR:
        return f"<{type(value).__name__} of {len(value)} entries>"
    try:
        r = repr(value)
    except (RecursionError, ValueError):  # pragma: no cover - deeply nested or unprintable values
        return f"<{type(value).__name__}>"
    return r if len(r) <= MAX_VALUE_REPR else r[: MAX_VALUE_REPR - 25] + f"... ({len(r)} characters)"


class EnvelopeError(InputError):
    """A vehicle model cannot fly the given settings (the SITL plane port has no trim at the
    mission's airspeed, say); the caller may fly another model instead."""


class PlanningError(LrtaMavError):
    """The planner could not produce a feasible path (says why and within what depth)."""

    exit_code = EXIT_PLANNING
