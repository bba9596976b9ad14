"""Cancellation requested from outside a transfer (Ctrl-C / SIGTERM in the command line).

The library never installs signal handlers: the command does and calls :meth:`CancelToken.cancel`;
the session checks the token between messages and stops the transfer with
:class:`~lrta_mav.uplink.errors.Interrupted`, so that the uploader can cancel the open transfer on
the vehicle and restore the previous mission. A second request during that restore aborts it.
"""

from __future__ import annotations


class CancelToken:
    """A counter of cancellation requests, safe to bump from a signal handler."""

    def __init__(self) -> None:
        self._count = 0
        self.reason = "interrupted"

    def cancel(self, reason: str = "interrupted") -> None:
        """Ask the running operation to stop (call again to abort its clean-up)."""
        # no lock: a lock taken in a signal handler could deadlock with the interrupted main thread
        self._count += 1
        self.reason = reason

    @property
    def count(self) -> int:
        """How many times :meth:`cancel` was called."""
        return self._count
