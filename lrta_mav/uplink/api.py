"""Library API: upload (with backup, read-back check and restore), download, clear.

The uploader never writes files: the backup it downloads is handed to the caller's
``save_backup`` callback (the command writes it through :mod:`lrta_mav.formats`) before anything is
uploaded.

Example
-------
>>> from lrta_mav.formats.reader import read_mission_file
>>> from lrta_mav.uplink import upload_mission
>>> report = upload_mission("udpout:127.0.0.1:14550", read_mission_file("m.waypoints"))
... # doctest: +SKIP
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from lrta_mav.autopilots import Profile, compare, home_item, storage_problems
from lrta_mav.errors import InputError
from lrta_mav.formats.reader import MissionFile
from lrta_mav.items import MissionItem, renumber
from lrta_mav.uplink.cancel import CancelToken
from lrta_mav.uplink.errors import (
    MIXED,
    NEW,
    NEW_UNVERIFIED,
    RESTORED,
    STATE_TEXT,
    UNCHANGED,
    Interrupted,
    MissionError,
    MissionResultError,
    MixedMissionError,
    VerificationError,
)
from lrta_mav.uplink.link import VehicleSession, open_connection
from lrta_mav.uplink.results import MAV_MISSION_NO_SPACE
from lrta_mav.uplink.timing import Timing
from lrta_mav.uplink.transfer import (
    FinalAckMissing,
    Progress,
    TransferStats,
    cancel_transfer,
    clear_items,
    download_wire,
    upload_items,
)
from lrta_mav.uplink.urls import LinkUrl
from lrta_mav.wire import WireItem, encode_items


@dataclass
class UploadReport:
    """What :func:`upload_mission` did.

    Attributes
    ----------
    autopilot : str
        ``ArduPilot``, ``PX4`` or ``autopilot <n> (generic)``.
    profile : str
        The autopilot profile used (:mod:`lrta_mav.autopilots`).
    target_system, target_component : int
        Ids the mission was addressed to.
    items : tuple of MissionItem
        Exactly what was uploaded (with ArduPilot's home row at 0).
    verified : bool
        True when the read-back matched (False only with ``verify=False`` and a final ACK).
    vehicle : str
        Final state (``new`` or ``new-unverified``).
    normalised : list of str
        What the vehicle changed, as its storage model says (accepted).
    backup : tuple of MissionItem
        The mission on the vehicle before the upload (as it read back).
    backup_path : str or None
        Where ``save_backup`` put it.
    retries, repeats, attempts : int
        Timeouts that led to a re-send, requests the vehicle repeated, upload attempts.
    tolerated_acks : list of str
        Mid-transfer ``INVALID_SEQUENCE`` ACKs that were tolerated.
    rtt_s : float or None
        Smoothed round-trip time measured [s].
    duration_s : float
        Time of the whole operation [s].
    events : list of str
        Notable events (retries, tolerated ACKs, vehicle messages).
    history : list of str
        What happened, step by step.
    """

    autopilot: str
    profile: str
    target_system: int
    target_component: int
    items: tuple[MissionItem, ...]
    verified: bool
    vehicle: str = NEW
    normalised: list[str] = field(default_factory=list)
    backup: tuple[MissionItem, ...] = ()
    backup_path: str | None = None
    retries: int = 0
    repeats: int = 0
    attempts: int = 1
    tolerated_acks: list[str] = field(default_factory=list)
    rtt_s: float | None = None
    duration_s: float = 0.0
    events: list[str] = field(default_factory=list)
    history: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Backup:
    """The mission found on the vehicle before an upload, handed to ``save_backup``.

    Attributes
    ----------
    rows : tuple of MissionItem
        As read back (ArduPilot: home at seq 0).
    mission : MissionFile
        The same as items + home, ready for a writer (``formats.wpl.mission_wpl_text``).
    profile : Profile
        The vehicle's profile.
    target_system : int
        The vehicle's system id.
    """

    rows: tuple[MissionItem, ...]
    mission: MissionFile
    profile: Profile
    target_system: int


#: save_backup(backup) -> path written (or None)
SaveBackup = Callable[[Backup], "str | None"]
#: check_params(session) -> what was checked (a line for the history) or None; raises ParameterError to refuse
CheckParams = Callable[[VehicleSession], "str | None"]


class _Opened:
    """Context manager: a session on a URL (opened and closed here) or on a given connection."""

    def __init__(self, conn_or_url: Any, baud: int, timing: Timing, clock: Callable[[], float],
                 log: Callable[[str], None] | None, cancel: CancelToken | None,
                 target: tuple[int | None, int | None]) -> None:
        self.own = isinstance(conn_or_url, (str, LinkUrl))
        self.conn = open_connection(conn_or_url, baud=baud) if self.own else conn_or_url
        self.session = VehicleSession(self.conn, timing, clock=clock, log=log, cancel=cancel)
        self.target = target

    def __enter__(self) -> VehicleSession:
        try:
            self.session.wait_heartbeat(*self.target)
        except MissionError as exc:
            exc.vehicle = UNCHANGED  # nothing was sent to any vehicle yet
            self.__exit__()
            raise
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
                 clock: Callable[[], float] = time.monotonic, log: Callable[[str], None] | None = None,
                 cancel: CancelToken | None = None, target_system: int | None = None,
                 target_component: int | None = None) -> _Opened:
    """Context manager yielding a :class:`VehicleSession` once the vehicle is chosen.

    ``with open_session(url) as s: rows = download_items(s)``; a URL is opened and closed here,
    a connection object is used as is.
    """
    return _Opened(conn_or_url, baud, timing or Timing(), clock, log, cancel, (target_system, target_component))


def as_mission(items: MissionFile | Sequence[MissionItem], *, home_row: MissionItem | None = None,
               source: str = "mission") -> MissionFile:
    """A :class:`MissionFile` from a file already read, or from mission items (no home row) and
    an optional home row."""
    if isinstance(items, MissionFile):
        return items
    home = None if home_row is None else (home_row.lat_deg, home_row.lon_deg, home_row.alt_m)
    return MissionFile(tuple(items), home, "items", source, home_row=home_row)


def rows_for(profile: Profile, mission: MissionFile) -> tuple[MissionItem, ...]:
    """The item list to send to a vehicle of ``profile``.

    A home-at-seq-0 vehicle (ArduPilot) gets the file's own home row, or -- when the file has none --
    a placeholder in front (so the first real item is never overwritten); other vehicles get the
    mission items only.
    """
    if not profile.home_at_seq0:
        return tuple(mission.items)
    item_current = any(it.current for it in mission.items)
    if mission.home_row is not None:
        row = replace(mission.home_row, current=0) if item_current else mission.home_row
        return renumber([row, *mission.items])
    if mission.home is not None:
        return renumber([home_item(*mission.home, current=int(not item_current)), *mission.items])
    first = next((it for it in mission.items if it.lat_deg or it.lon_deg), None)
    placeholder = home_item(first.lat_deg if first else 0.0, first.lon_deg if first else 0.0, 0.0,
                            current=int(not item_current))
    return renumber([placeholder, *mission.items])


def backup_mission(profile: Profile, rows: tuple[MissionItem, ...], home_position: tuple[float, float, float] | None,
                   source: str = "vehicle") -> MissionFile:
    """The rows a vehicle read back as a :class:`MissionFile` (home split off for ArduPilot)."""
    if profile.home_at_seq0 and rows:
        r0 = rows[0]
        return MissionFile(renumber(list(rows[1:])), (r0.lat_deg, r0.lon_deg, r0.alt_m), "vehicle", source,
                           autopilot=profile.name, home_row=r0)
    home = home_position
    if home is None:
        first = next((it for it in rows if it.lat_deg or it.lon_deg), None)
        home = (first.lat_deg, first.lon_deg, 0.0) if first else None
    return MissionFile(tuple(rows), home, "vehicle", source, autopilot=profile.name)


class _Upload:
    """One safe upload: the state machine behind :func:`upload_mission`."""

    def __init__(self, s: VehicleSession, mission: MissionFile, *, verify: bool, restore: bool,
                 save_backup: SaveBackup | None, check_params: CheckParams | None,
                 progress: Progress | None) -> None:
        self.s = s
        self.mission = mission
        self.verify = verify
        self.restore = restore
        self.save_backup = save_backup
        self.check_params = check_params
        self.progress = progress
        self.history: list[str] = []
        self.vehicle = UNCHANGED
        self.backup_rows: tuple[MissionItem, ...] = ()
        self.backup_wire: tuple[WireItem, ...] = ()
        self.backup_path: str | None = None
        self.stats = TransferStats()

    def phase(self, name: str) -> Progress | None:
        progress = self.progress
        if progress is None:
            return None
        return lambda _p, done, total: progress(name, done, total)

    def record(self, line: str) -> None:
        self.history.append(line)
        self.s.log(line)

    # ------------------------------------------------------------------ steps
    def run(self) -> UploadReport:
        s = self.s
        prof = s.profile
        encode_items(self.mission.items, source=self.mission.source)  # the user's items, in their numbering
        rows = rows_for(prof, self.mission)
        wires = prof.to_send(encode_items(rows, source=self.mission.source))
        problems = storage_problems(prof, wires, mav_type=s.mav_type)
        if problems:
            raise InputError(f"{prof.label} cannot store this mission as given: {problems[0]}"
                             + (f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""),
                             source=self.mission.source)
        if self.check_params is not None:
            try:
                said = self.check_params(s)
            except MissionError as exc:
                exc.vehicle = UNCHANGED
                exc.history = [*self.history, f"params: {exc.message}"]
                raise
            if said:
                self.record(said)
        self._backup()
        try:
            self._upload(wires)
            verified, normalised = self._verify(wires)
        except BaseException as exc:  # noqa: BLE001 - every failure goes through cancel + restore
            raise self._fail(exc) from (None if isinstance(exc, MissionError) else exc)
        self.vehicle = NEW if verified else NEW_UNVERIFIED
        st = self.stats
        return UploadReport(
            autopilot=s.autopilot_name, profile=prof.name, target_system=s.target_system,
            target_component=s.target_component, items=rows, verified=verified, vehicle=self.vehicle,
            normalised=normalised, backup=self.backup_rows, backup_path=self.backup_path, retries=st.retries,
            repeats=st.repeats, attempts=st.attempts, tolerated_acks=list(st.tolerated_acks), rtt_s=s.rtt.srtt,
            events=list(s.events), history=list(self.history))

    def _backup(self) -> None:
        s = self.s
        try:
            self.backup_wire = download_wire(s, progress=self.phase("backup"), phase="backup")
        except BaseException as exc:  # noqa: BLE001
            err = _as_mission_error(exc, "backup")
            if isinstance(err, Interrupted):
                err.step = "backup"
            if not isinstance(err, MissionResultError):
                self.record(cancel_transfer(s, "backup download"))
            err.vehicle = UNCHANGED
            what = "was interrupted" if isinstance(err, Interrupted) else "failed"
            err.note = f"the backup download {what} before anything was uploaded: " + STATE_TEXT[UNCHANGED]
            err.history = [*self.history, f"backup: {err.step}: {err.message}"]
            raise err from (None if isinstance(exc, MissionError) else exc)
        self.backup_rows = tuple(w.item() for w in self.backup_wire)
        self.record(f"backup: downloaded the vehicle's {len(self.backup_rows)} items")
        if self.save_backup is not None:
            backup = Backup(self.backup_rows, backup_mission(s.profile, self.backup_rows, s.home_position),
                            s.profile, s.target_system)
            self.backup_path = self.save_backup(backup)
            if self.backup_path:
                self.record(f"backup: saved to {self.backup_path}")

    def _upload(self, wires: tuple[WireItem, ...]) -> None:
        s = self.s
        n = len(wires)
        self.record(f"upload: sending {n} items (MISSION_COUNT {n})")
        for attempt in (1, 2):
            try:
                upload_items(s, wires, progress=self.phase("upload"), stats=self.stats)
                self.record(f"upload: the vehicle requested all {n} items and accepted them (final MISSION_ACK)"
                            + (f" after {self.stats.attempts} attempts" if self.stats.attempts > 1 else ""))
                return
            except MissionResultError as exc:
                if exc.result == MAV_MISSION_NO_SPACE and exc.step == "upload: MISSION_COUNT" and attempt == 1:
                    wait = s.timing.no_space_retry_s
                    self.record(f"upload: the vehicle refused {n} items for lack of space (MAV_MISSION_NO_SPACE); "
                                f"right after boot this can be transient: retrying once in {wait:g} s")
                    s.pause(wait)
                    continue
                if exc.result == MAV_MISSION_NO_SPACE and attempt == 2:
                    exc.message += (f" [refused twice, {s.timing.no_space_retry_s:g} s apart: the vehicle may really "
                                    f"have room for fewer than {n} items, or still be starting up]")
                raise
            except FinalAckMissing:
                self.record(f"upload: all {n} items were requested and sent but the final MISSION_ACK did not "
                            "arrive (lost?): the read-back decides")
                self._final_ack_lost = True
                return

    _final_ack_lost = False

    def _verify(self, wires: tuple[WireItem, ...]) -> tuple[bool, list[str]]:
        s = self.s
        if not self.verify and not self._final_ack_lost:
            self.record("verify: skipped (not asked)")
            return False, []
        got = download_wire(s, progress=self.phase("verify"), phase="verify")
        cmp = compare(s.profile, wires, got, mav_type=s.mav_type)
        if not cmp.equal:
            self.record(f"verify: the read-back differs from what was sent ({len(cmp.diffs)} differences)")
            raise VerificationError(list(cmp.diffs))
        self.record(f"verify: read back {len(got)} items, equal to what was sent in {s.profile.label}'s "
                    f"stored form ({len(cmp.normalised)} normalisations)")
        return True, list(cmp.normalised)

    # ------------------------------------------------------------------ failure path
    def _new_items_reached(self) -> str:
        st = self.stats
        n = len(self.mission.items)
        if st.final_ack:
            return f"the vehicle had received and accepted the whole new mission ({st.items_requested} items)"
        if self._final_ack_lost:
            return (f"the vehicle had been sent all {st.items_requested} new items but its final MISSION_ACK never "
                    "came")
        if st.items_sent:
            return f"the vehicle had requested {st.items_requested} of the new items ({st.items_sent} sent)"
        return f"none of the {n} new items had been requested"

    def _fail(self, exc: BaseException) -> MissionError:
        s = self.s
        err = _as_mission_error(exc, "upload")
        interrupted = isinstance(err, Interrupted)
        if interrupted:
            err.step = "verify" if (self.stats.final_ack or self._final_ack_lost) else "upload"
        self.record(f"{'interrupted' if interrupted else 'failed'} at {err.step}: {err.message}")
        if not isinstance(err, (VerificationError, MissionResultError)) or interrupted:
            self.record(cancel_transfer(s, "the open transfer"))
        reached = self._new_items_reached()
        if not self.restore:
            err.vehicle = MIXED if (self.stats.items_sent or self.stats.final_ack) else UNCHANGED
            err.note = f"{reached}; restore switched off: {STATE_TEXT[err.vehicle]}"
            return self._finish(err)
        if not self.stats.items_sent and not self.stats.final_ack:
            try:
                untouched = self._still_backup()
            except BaseException:  # noqa: BLE001 - could not tell: restore anyway
                untouched = False
            if untouched:
                err.vehicle = UNCHANGED
                err.note = f"{reached}; the read-back shows the previous mission untouched: {STATE_TEXT[UNCHANGED]}"
                return self._finish(err)
        try:
            self._restore()
        except BaseException as rexc:  # noqa: BLE001 - a failed restore: one more read-back decides
            restore_err = _as_mission_error(rexc, "restore")
            if isinstance(restore_err, Interrupted):
                self.record("restore: aborted by a second interruption")
                self.record(cancel_transfer(s, "the restore"))
                mixed = MixedMissionError(err, restore_err, self.backup_path)
                mixed.note = f"{reached}; the restore was aborted"
                return self._finish(mixed)
            self.record(f"restore: failed at {restore_err.step}: {restore_err.message}")
            try:
                still = self._still_backup()
            except BaseException:  # noqa: BLE001
                still = False
            if still:
                err.vehicle = RESTORED
                err.note = (f"{reached}; the restore upload failed too ({restore_err.message}), but the read-back "
                            f"shows the vehicle still holds its previous mission ({len(self.backup_rows)} items, "
                            "verified)")
                return self._finish(err)
            mixed = MixedMissionError(err, restore_err, self.backup_path)
            mixed.note = reached
            return self._finish(mixed)
        err.vehicle = RESTORED
        err.note = (f"{reached}; the previous mission ({len(self.backup_rows)} items) was then restored and verified"
                    if (self.stats.items_sent or self.stats.final_ack) else
                    f"{reached}; the previous mission ({len(self.backup_rows)} items) was restored and verified")
        return self._finish(err)

    def _finish(self, err: MissionError) -> MissionError:
        err.history = list(self.history)
        err.backup_path = self.backup_path
        if err.vehicle is None:
            err.vehicle = MIXED
        return err

    def _still_backup(self) -> bool:
        got = download_wire(self.s, phase="check")
        same = compare(self.s.profile, self.backup_wire, got, mav_type=self.s.mav_type).equal
        self.record(f"check: the vehicle {'still holds' if same else 'does NOT hold'} its previous mission "
                    f"({len(got)} items read back)")
        return same

    def _restore(self) -> None:
        s = self.s
        wires = s.profile.to_send(self.backup_wire)
        self.record(f"restore: uploading the previous {len(wires)} items")
        stats = TransferStats()
        try:
            upload_items(s, wires, progress=self.phase("restore"), stats=stats)
        except FinalAckMissing:
            self.record("restore: final MISSION_ACK missing; the read-back decides")
        got = download_wire(s, phase="restore check")
        cmp = compare(s.profile, wires, got, mav_type=s.mav_type)
        if not cmp.equal:
            raise VerificationError(list(cmp.diffs))
        self.record(f"restore: the previous {len(wires)} items are back and verified")


def _as_mission_error(exc: BaseException, step: str) -> MissionError:
    if isinstance(exc, MissionError):
        return exc
    if isinstance(exc, KeyboardInterrupt):
        return Interrupted("interrupted by the user", step=step)
    return MissionError(f"unexpected error {type(exc).__name__}: {exc}", step=step)


def upload_mission(conn_or_url: Any, mission: MissionFile | Sequence[MissionItem], *, verify: bool = True,
                   save_backup: SaveBackup | None = None, restore: bool = True, baud: int = 57600,
                   timing: Timing | None = None, clock: Callable[[], float] = time.monotonic,
                   progress: Progress | None = None, log: Callable[[str], None] | None = None,
                   cancel: CancelToken | None = None, target_system: int | None = None,
                   target_component: int | None = None, check_params: CheckParams | None = None) -> UploadReport:
    """Upload a mission safely: back up, upload, read back and compare, restore on any failure.

    Parameters
    ----------
    conn_or_url : str or connection
        A connection URL (any accepted spelling; opened and closed here) or an open ``mavutil``
        connection.
    mission : MissionFile or sequence of MissionItem
        The mission (a file read by :func:`lrta_mav.formats.reader.read_mission_file`, or the
        mission items proper, without a home row).
    verify : bool
        Download the mission after the upload and compare it in the vehicle's stored space
        (default). Without it the mission is still read back when the final ACK was lost.
    save_backup : callable, optional
        ``save_backup(Backup) -> path``: called with the vehicle's previous mission before anything
        is uploaded (the command writes the file).
    restore : bool
        On failure re-upload the backed-up mission (default).
    baud : int
        Serial baud rate [bit/s] when the URL gives none.
    timing : Timing, optional
        Timeouts and retries.
    clock : callable
        Monotonic clock [s].
    progress : callable, optional
        ``progress(phase, done, total)`` with phase ``backup``, ``upload``, ``verify``, ``restore``.
    log : callable, optional
        Receives one line per notable event.
    cancel : CancelToken, optional
        Cancellation requests (Ctrl-C): the open transfer is cancelled and the previous mission
        restored; a second request aborts the restore.
    target_system, target_component : int, optional
        The vehicle to talk to (needed when several answer on the link).
    check_params : callable, optional
        ``check_params(session) -> str | None``, called before the backup (its text goes into the history);
        raises to refuse the upload.

    Returns
    -------
    UploadReport

    Raises
    ------
    InputError
        Bad local list, or values the vehicle cannot store (nothing sent).
    LinkError
        No link or no HEARTBEAT (vehicle untouched).
    MissionError
        The transfer or the check failed; ``vehicle`` / ``note`` / ``history`` say what the vehicle
        holds and what happened (``Interrupted`` for Ctrl-C).
    MixedMissionError
        The upload failed and the restore failed: the vehicle holds a mixed mission.
    """
    mf = as_mission(mission)
    if not mf.items:
        raise InputError("mission has no items (use 'lrta-mav clear' to clear a vehicle)", source=mf.source)
    timing = timing or Timing()
    t0 = clock()
    with _Opened(conn_or_url, baud, timing, clock, log, cancel, (target_system, target_component)) as s:
        rep = _Upload(s, mf, verify=verify, restore=restore, save_backup=save_backup, check_params=check_params,
                      progress=progress).run()
        rep.duration_s = clock() - t0
        return rep


@dataclass(frozen=True)
class Download:
    """A downloaded mission.

    Attributes
    ----------
    rows : tuple of MissionItem
        As read back (ArduPilot: home at seq 0).
    mission : MissionFile
        Items + home, ready for a writer.
    autopilot : str
        Label of the vehicle's autopilot.
    profile : Profile
        Its profile.
    """

    rows: tuple[MissionItem, ...]
    mission: MissionFile
    autopilot: str
    profile: Profile


def download_mission(conn_or_url: Any, *, baud: int = 57600, timing: Timing | None = None,
                     clock: Callable[[], float] = time.monotonic, progress: Progress | None = None,
                     log: Callable[[str], None] | None = None, cancel: CancelToken | None = None,
                     target_system: int | None = None, target_component: int | None = None) -> Download:
    """Download the vehicle's mission (as stored: ArduPilot's item 0 is its home).

    Raises
    ------
    LinkError, MissionError
        As :func:`upload_mission` (an interrupted download is cancelled on the vehicle first).
    """
    with _Opened(conn_or_url, baud, timing or Timing(), clock, log, cancel, (target_system, target_component)) as s:
        try:
            wires = download_wire(s, progress=progress)
        except BaseException as exc:  # noqa: BLE001
            err = _as_mission_error(exc, "download")
            if not isinstance(err, MissionResultError):
                cancel_transfer(s, "download")
            err.vehicle = UNCHANGED
            raise err from (None if isinstance(exc, MissionError) else exc)
        rows = tuple(w.item() for w in wires)
        return Download(rows, backup_mission(s.profile, rows, s.home_position), s.autopilot_name, s.profile)


def clear_mission(conn_or_url: Any, *, baud: int = 57600, timing: Timing | None = None,
                  clock: Callable[[], float] = time.monotonic, log: Callable[[str], None] | None = None,
                  cancel: CancelToken | None = None, target_system: int | None = None,
                  target_component: int | None = None) -> str:
    """Clear the vehicle's mission (``MISSION_CLEAR_ALL``); returns the autopilot name."""
    with _Opened(conn_or_url, baud, timing or Timing(), clock, log, cancel, (target_system, target_component)) as s:
        clear_items(s)
        return s.autopilot_name


__all__ = ["Backup", "Download", "UploadReport", "as_mission", "backup_mission", "clear_mission",
           "download_mission", "open_session", "rows_for", "upload_mission"]
