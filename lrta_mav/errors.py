"""The project's exception hierarchy.

Every error meant for a user derives from :class:`LrtaMavError`; the command line prints its
message on one line and exits with :attr:`LrtaMavError.exit_code`, never with a traceback.
"""

from __future__ import annotations

from typing import Any

#: ``lrta-mav replay``: the log was read and scored, but the mission was not achieved (a target
#: not seen inside the planned window, or a path waypoint not reached). Other commands' codes:
#: 0 success, 1 other error, 2 bad input (:class:`InputError`), 3 planning failed
#: (:class:`PlanningError`), 4-7 uplink (docs/MAVLINK_UPLOADER.md), 130 interrupted.
EXIT_MISSION_NOT_ACHIEVED = 8


class LrtaMavError(Exception):
    """Base of all errors the command line reports as one clear line."""

    exit_code: int = 1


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

    exit_code = 2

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


class PlanningError(LrtaMavError):
    """The planner could not produce a feasible path (says why and within what depth)."""

    exit_code = 3
