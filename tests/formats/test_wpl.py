"""QGC WPL 110: strict line format, round trips through pymavlink's mavwp and our reader, bad files."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from pymavlink import mavwp

from lrta_mav.errors import InputError
from lrta_mav.formats.wpl import format_wpl, parse_wpl, read_wpl, write_wpl
from lrta_mav.items import MissionItem
from lrta_mav.mission import PlannedMission

INT = r"-?\d+"
FLOAT8 = r"-?\d+\.\d{8,}"
FLOAT = r"-?\d+\.\d+"


def _check_strict(text: str) -> int:
    assert text.endswith("\n") and "\r" not in text
    lines = text.split("\n")[:-1]
    assert lines[0] == "QGC WPL 110"
    for n, line in enumerate(lines[1:]):
        f = line.split("\t")
        assert len(f) == 12, line
        for i in (0, 1, 2, 3, 11):
            assert re.fullmatch(INT, f[i]), (i, line)
        for i in (4, 5, 6, 7, 10):
            assert re.fullmatch(FLOAT, f[i]), (i, line)
        assert re.fullmatch(FLOAT8, f[8]) and re.fullmatch(FLOAT8, f[9]), line
        assert int(f[0]) == n
    return len(lines) - 1


def test_every_written_line_is_strict(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.waypoints"
    write_wpl(path, planned_three.items)
    text = path.read_bytes().decode("utf-8")
    assert _check_strict(text) == len(planned_three.items)


def test_home_at_seq0_for_ardupilot(planned_three: PlannedMission) -> None:
    home = planned_three.items[0]
    assert home.seq == 0 and home.current == 1 and home.frame == 0 and home.command == 16
    assert all(it.current == 0 for it in planned_three.items[1:])


def test_round_trip_through_mavwp(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.waypoints"
    write_wpl(path, planned_three.items)
    loader = mavwp.MAVWPLoader()
    n = loader.load(str(path))
    assert n == len(planned_three.items) == loader.count()
    for it in planned_three.items:
        w = loader.wp(it.seq)
        assert (w.seq, w.command, w.frame, w.current, w.autocontinue) == \
            (it.seq, it.command, it.frame, it.current, it.autocontinue)
        assert abs(w.x - it.lat_deg) < 1e-8 and abs(w.y - it.lon_deg) < 1e-8
        assert abs(w.z - it.alt_m) < 1e-6
        for a, b in ((w.param1, it.param1), (w.param2, it.param2), (w.param3, it.param3),
                     (w.param4, it.param4)):
            assert abs(a - b) < 1e-8


def test_round_trip_through_our_reader(planned_three: PlannedMission, tmp_path: Path) -> None:
    path = tmp_path / "m.waypoints"
    write_wpl(path, planned_three.items)
    back = read_wpl(path)
    assert len(back) == len(planned_three.items)
    for a, b in zip(back, planned_three.items, strict=True):
        assert (a.seq, a.command, a.frame, a.current, a.autocontinue) == \
            (b.seq, b.command, b.frame, b.current, b.autocontinue)
        assert abs(a.lat_deg - b.lat_deg) <= 5e-9 and abs(a.lon_deg - b.lon_deg) <= 5e-9
        assert abs(a.param2 - b.param2) <= 5e-9 and abs(a.alt_m - b.alt_m) <= 5e-7


def test_mavwp_written_file_is_readable(planned_three: PlannedMission, tmp_path: Path) -> None:
    # the other way round: a file pymavlink wrote is read by our reader
    path = tmp_path / "m.waypoints"
    write_wpl(path, planned_three.items)
    loader = mavwp.MAVWPLoader()
    loader.load(str(path))
    out = tmp_path / "pymavlink.waypoints"
    loader.save(str(out))
    back = read_wpl(out)
    assert len(back) == len(planned_three.items)
    # pymavlink writes few decimals: about 0.1 m
    assert all(abs(a.lat_deg - b.lat_deg) < 2e-6 for a, b in zip(back, planned_three.items, strict=True))


@pytest.mark.parametrize("text, field", [
    ("QGC WPL 100\n", "line 1"),
    ("", "line 1"),
    ("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t1\t2\t3\n", "line 2"),
    ("QGC WPL 110\n0 1 0 16 0 0 0 0 1 2 3 1\n", "line 2"),
    ("QGC WPL 110\n0\t1\t0\tx\t0\t0\t0\t0\t1\t2\t3\t1\n", "line 2"),
    ("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\tnan\t2\t3\t1\n", "line 2"),
    ("QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\t1\t2\t3\t1\n2\t0\t3\t16\t0\t0\t0\t0\t1\t2\t3\t1\n", "line 3"),
])
def test_bad_files_name_the_line(text: str, field: str) -> None:
    with pytest.raises(InputError) as exc:
        parse_wpl(text, source="bad.waypoints")
    assert exc.value.field == field and "bad.waypoints" in str(exc.value)


def test_non_finite_item_is_refused() -> None:
    with pytest.raises(InputError):
        format_wpl([MissionItem(seq=0, command=16, lat_deg=float("inf"))])


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(InputError, match="no such file"):
        read_wpl(tmp_path / "missing.waypoints")
