"""Library API: upload (with backup, read-back check and restore), download, clear.

Example
-------
>>> from lrta_mav.uplink import upload_mission
>>> report = upload_mission("udpout:127.0.0.1:14550", items, backup_path="before.waypoints")
... # doctest: +SKIP
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from lrta_mav.errors import InputError
from lrta_mav.formats.wpl import write_wpl
from lrta_mav.items import MissionItem, renumber
from lrta_mav.uplink.convert import check_items
from lrta_mav.uplink.errors import MissionError, MixedMissionError, VerificationError
from lrta_mav.uplink.link import VehicleSession, open_connection
from lrta_mav.uplink.timing import Timing
from lrta_mav.uplink.transfer import Progress, clear_items, download_items, upload_items
from lrta_mav.uplink.verify import compare_missions


@dataclass
class UploadReport:
    """What :func:`upload_mission` did.

    Attributes
    ----------
    autopilot : str
        ``"ArduPilot"``, ``"PX4"`` or ``"autopilot <n>"``.
    target_system, target_component : int
        Ids the mission was addressed to.
    items : tuple of MissionItem
        Exactly what was uploaded (home item handled for the autopilot).
    verified : bool
        True when the read-back matched (False only with ``verify=False``).
    tolerated : list of str
        Normalisations of the read-back that were accepted.
    backup : tuple of MissionItem
        The mission on the vehicle before the upload.
    backup_path : str or None
        Where the backup was written.
    retries, repeats : int
        Timeouts that led to a re-send, and requests the vehicle repeated.
    tolerated_acks : list of str
        Mid-transfer ``INVALID_SEQUENCE`` ACKs that were tolerated.
    duration_s : float
        Wall time of the whole operation [s].
    events : list of str
        Notable events (retries, tolerated ACKs).
    """

    autopilot: str
    target_system: int
    target_component: int
    items: tuple[MissionItem, ...]
    verified: bool
    tolerated: list[str] = field(default_factory=list)
    backup: tuple[MissionItem, ...] = ()
    backup_path: str | None = None
    retries: int = 0
    repeats: int = 0
    tolerated_acks: list[str] = field(default_factory=list)
    duration_s: float = 0.0
    events: list[str] = field(default_factory=list)


class _Opened:
    """Context manager: a session on a URL (opened and closed here) or on a given connection."""

    def __init__(self, conn_or_url: Any, baud: int, timing: Timing,
                 clock: Callable[[], float], log: Callable[[str], None] | None) -> None:
        self.own = isinstance(conn_or_url, str)
        self.conn = open_connection(conn_or_url, baud=baud) if self.own else conn_or_url
        self.session = VehicleSession(self.conn, timing, clock=clock, log=log)

    def __enter__(self) -> VehicleSession:
        try:
            self.session.wait_heartbeat()
        except BaseException:
            self.__exit__()
            raise
        return self.session

    def __exit__(self, *exc: object) -> None:
        if self.own:
            try:
                self.conn.close()
            except Exception:  # noqa: BLE001 - closing a dead link must not hide the real error
                pass


def open_session(conn_or_url: Any, *, baud: int = 57600, timing: Timing | None = None,
                 clock: Callable[[], float] = time.monotonic,
                 log: Callable[[str], None] | None = None) -> _Opened:
    """Context manager yielding a :class:`VehicleSession` after the autopilot's HEARTBEAT.

    ``with open_session(url) as s: items = download_items(s)``; a URL is opened and closed here,
    a connection object is used as is.
    """
    return _Opened(conn_or_url, baud, timing or Timing(), clock, log)


def mission_for_autopilot(items: Sequence[MissionItem], *, ardupilot: bool,
                          includes_home: bool) -> tuple[MissionItem, ...]:
    """The item list to send to this autopilot.

    ArduPilot keeps home at seq 0 and overwrites it; PX4 has no home item. ``includes_home`` says
    whether ``items[0]`` is a home placeholder (the QGC WPL convention). For ArduPilot without
    one, a placeholder is put in front (so the user's first real item is not overwritten); for
    PX4 with one, it is dropped.
    """
    items = tuple(items)
    if ardupilot:
        if includes_home:
            return items
        first = next((it for it in items if it.lat_deg or it.lon_deg), None)
        home = MissionItem(seq=0, command=16, frame=0, current=1,
                           lat_deg=first.lat_deg if first else 0.0,
                           lon_deg=first.lon_deg if first else 0.0, alt_m=0.0)
        return renumber([home, *items])
    if includes_home:
        return renumber(items[1:])
    return items


def upload_mission(conn_or_url: Any, items: Sequence[MissionItem], *, verify: bool = True,
                   backup_path: str | None = None, includes_home: bool = True,
                   restore: bool = True, baud: int = 57600, timing: Timing | None = None,
                   clock: Callable[[], float] = time.monotonic,
                   progress: Progress | None = None,
                   log: Callable[[str], None] | None = None) -> UploadReport:
    """Upload a mission safely: back up, upload, read back and compare, restore on failure.

    Parameters
    ----------
    conn_or_url : str or connection
        A pymavlink URL (opened and closed here) or an open ``mavutil`` connection.
    items : sequence of MissionItem
        The mission, ``seq`` 0, 1, 2, ...
    verify : bool
        Download the mission after the upload and compare it item by item (default).
    backup_path : str, optional
        Write the mission found on the vehicle before the upload here (QGC WPL 110).
    includes_home : bool
        ``items[0]`` is a home placeholder (QGC WPL convention); see :func:`mission_for_autopilot`.
    restore : bool
        On failure re-upload the backed-up mission (default).
    baud : int
        Serial baud rate [bit/s].
    timing : Timing, optional
        Timeouts and retries.
    clock : callable
        Monotonic clock [s].
    progress : callable, optional
        ``progress(phase, done, total)`` with phase ``backup``, ``upload``, ``verify``, ``restore``.
    log : callable, optional
        Receives one line per notable event.

    Returns
    -------
    UploadReport

    Raises
    ------
    InputError
        Bad local list (nothing sent).
    LinkError
        No link or no HEARTBEAT (vehicle untouched).
    MissionError
        The transfer or the check failed; ``restored`` / ``note`` say what the vehicle holds.
    MixedMissionError
        The upload failed and the restore failed: the vehicle holds a mixed mission.
    """
    check_items(items)
    timing = timing or Timing()
    t0 = clock()

    def phase(name: str) -> Progress | None:
        if progress is None:
            return None
        return lambda _p, done, total: progress(name, done, total)

    with _Opened(conn_or_url, baud, timing, clock, log) as s:
        to_send = mission_for_autopilot(items, ardupilot=s.is_ardupilot, includes_home=includes_home)
        check_items(to_send)
        try:
            backup = download_items(s, progress=phase("backup"))
        except MissionError as exc:
            exc.untouched = True
            exc.note = "nothing was uploaded: the vehicle's mission was not changed"
            raise
        if backup_path:
            try:
                write_wpl(backup_path, backup)
            except (OSError, InputError) as exc:  # write_atomic reports OSError as InputError
                why = exc.message if isinstance(exc, InputError) else exc.strerror
                raise InputError(f"cannot write the backup file ({why}); nothing was "
                                 "uploaded", source=str(backup_path)) from None
        report = UploadReport(autopilot=s.autopilot_name, target_system=s.target_system,
                              target_component=s.target_component, items=to_send, verified=False,
                              backup=backup, backup_path=backup_path)
        try:
            stats = upload_items(s, to_send, progress=phase("upload"))
            report.retries, report.repeats = stats.retries, stats.repeats
            report.tolerated_acks = stats.tolerated_acks
            if verify:
                got = download_items(s, progress=phase("verify"))
                diffs, tolerated = compare_missions(to_send, got, ardupilot=s.is_ardupilot)
                if diffs:
                    raise VerificationError(diffs)
                report.tolerated = tolerated
                report.verified = True
        except MissionError as exc:
            if not restore:
                exc.note = "restore switched off: the vehicle may hold a MIXED mission"
                raise
            _restore(s, backup, exc, backup_path, phase("restore"))
            raise
        except KeyboardInterrupt:
            interrupted = MissionError("interrupted by the user", step="upload")
            _restore(s, backup, interrupted, backup_path, phase("restore"))
            raise
        report.duration_s = clock() - t0
        report.events = list(s.events)
        return report


def _restore(s: VehicleSession, backup: tuple[MissionItem, ...], exc: MissionError,
             backup_path: str | None, progress: Progress | None) -> None:
    """Put the backed-up mission back; raise :class:`MixedMissionError` if that fails.

    If the restore upload fails, one more read-back decides: when the vehicle still holds the
    backed-up mission (e.g. it never accepted the new one), the original error is raised with
    that said; otherwise the vehicle holds a mixed mission.
    """
    try:
        upload_items(s, backup, progress=progress)
        got = download_items(s)
        diffs, _tol = compare_missions(backup, got, ardupilot=s.is_ardupilot)
        if diffs:
            raise VerificationError(diffs)
    except MissionError as rexc:
        try:
            got = download_items(s)
            diffs, _tol = compare_missions(backup, got, ardupilot=s.is_ardupilot)
        except MissionError:
            diffs = ["read-back failed"]
        if diffs:
            raise MixedMissionError(exc, rexc, backup_path) from exc
        exc.restored = True
        exc.note = (f"the restore upload failed too ({rexc}), but the read-back shows the vehicle "
                    f"still holds its previous mission ({len(backup)} items, restored state "
                    "verified); nothing new was uploaded")
        return
    exc.restored = True
    exc.note = (f"the previous mission ({len(backup)} items) was restored and verified; "
                "nothing new was uploaded")


def download_mission(conn_or_url: Any, *, baud: int = 57600, timing: Timing | None = None,
                     clock: Callable[[], float] = time.monotonic,
                     progress: Progress | None = None,
                     log: Callable[[str], None] | None = None) -> tuple[MissionItem, ...]:
    """Download the vehicle's mission (as stored: ArduPilot's item 0 is its home).

    Raises
    ------
    LinkError, MissionError
        As :func:`upload_mission`.
    """
    with _Opened(conn_or_url, baud, timing or Timing(), clock, log) as s:
        return download_items(s, progress=progress)


def clear_mission(conn_or_url: Any, *, baud: int = 57600, timing: Timing | None = None,
                  clock: Callable[[], float] = time.monotonic,
                  log: Callable[[str], None] | None = None) -> str:
    """Clear the vehicle's mission (``MISSION_CLEAR_ALL``); returns the autopilot name."""
    with _Opened(conn_or_url, baud, timing or Timing(), clock, log) as s:
        clear_items(s)
        return s.autopilot_name


__all__ = ["UploadReport", "clear_mission", "download_mission", "mission_for_autopilot",
           "upload_mission"]
