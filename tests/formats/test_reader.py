"""The content-detecting mission reader: the format comes from the content, home rows are never
dropped silently, and bad files (mutations of real ones, odd paths) give one line naming the file,
field and value with exit 2 -- before any connection is opened."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from lrta_mav.cli import main
from lrta_mav.formats.plan import plan_text
from lrta_mav.formats.reader import read_mission_file, sniff
from tests.helpers.uplink import PROTOCOL, rows_a

WPL_TEXT = (PROTOCOL / "mission_25.waypoints").read_text()
NO_LINK = ["--connect", "udpout:127.0.0.1:9", "--heartbeat-timeout", "0.2", "-q"]


@pytest.mark.parametrize("name", ["m.waypoints", "m.txt", "m.wpl", "m.plan", "m.json", "noext"])
def test_format_from_content_not_suffix(tmp_path: Path, name: str) -> None:
    wpl = tmp_path / name
    wpl.write_text(WPL_TEXT)
    assert sniff(wpl) == "waypoints" and len(read_mission_file(wpl).items) == 24
    plan = tmp_path / f"p_{name}"
    plan.write_text(plan_text(read_mission_file(wpl).items, (-35.36, 149.16, 584.0)))
    assert sniff(plan) == "plan" and len(read_mission_file(plan).items) == 24


def test_mission_yaml_and_summary_are_recognised(tmp_path: Path) -> None:
    y = tmp_path / "mission.txt"
    y.write_text((Path(__file__).resolve().parents[2] / "missions" / "three_targets.yaml").read_text())
    assert sniff(y) == "mission"
    s = tmp_path / "s.dat"
    s.write_text(json.dumps({"format": "lrta-mav-summary", "version": 1}))
    assert sniff(s) == "summary"


def _mutations() -> list[tuple[str, bytes, str]]:
    lines = WPL_TEXT.splitlines()
    plan = json.loads(plan_text(read_mission_items(), (-35.36, 149.16, 584.0)))

    def w(ls: list[str]) -> bytes:
        return ("\n".join(ls) + "\n").encode()

    def p(mut) -> bytes:  # type: ignore[no-untyped-def]
        d = json.loads(json.dumps(plan))
        mut(d)
        return json.dumps(d).encode()

    row3 = lines[3].split("\t")

    def row(i: int, v: str) -> list[str]:
        r = list(row3)
        r[i] = v
        return [*lines[:3], "\t".join(r), *lines[4:]]

    return [
        ("header", w(["QGC WPL 120", *lines[1:]]), "line 1"),
        ("no header", w(lines[1:]), "not a mission file"),
        ("11 fields", w([*lines[:3], "\t".join(row3[:11]), *lines[4:]]), "line 4"),
        ("spaces", w([*lines[:3], " ".join(row3), *lines[4:]]), "line 4"),
        ("nan", w(row(8, "nan")), "line 4"),
        ("1e400", w(row(9, "1e400")), "line 4"),
        ("text param", w(row(4, "abc")), "line 4"),
        ("float seq", w(row(0, "2.5")), "line 4"),
        ("seq gap", w(row(0, "7")), "line 4"),
        ("current 2", w(row(1, "2")), "line 4"),
        ("frame 300", w(row(2, "300")), "line 4"),
        ("command 70000", w(row(3, "70000")), "line 4"),
        ("400 digits", w(row(10, "9" * 400)), "line 4"),
        ("lat 91", w(row(8, "91.0")), "item 2.lat_deg"),
        ("param 3.5e38", w(row(6, "3.5e38")), "item 2.param3"),
        ("NUL", WPL_TEXT.encode()[:100] + b"\x00" + WPL_TEXT.encode()[100:], "NUL"),
        ("latin-1", WPL_TEXT.encode() + b"\xe9\n", "UTF-8"),
        ("binary", bytes(range(256)) * 4, "NUL"),
        ("plan not json", b"{nope", "line 1"),
        ("plan dup key", b'{"fileType": "Plan", "fileType": "Plan"}', "duplicate"),
        ("plan NaN", p(lambda d: d["mission"]["items"][0]["params"].__setitem__(4, float("nan"))), "NaN"),
        ("plan params 3", p(lambda d: d["mission"]["items"][0].update(params=[0, 0, 0])), "mission.items[0].params"),
        ("plan command str", p(lambda d: d["mission"]["items"][0].update(command="22")), "mission.items[0].command"),
        ("plan frame -1", p(lambda d: d["mission"]["items"][0].update(frame=-1)), "mission.items[0].frame"),
        ("plan complex", p(lambda d: d["mission"]["items"][0].update(type="ComplexItem")), "mission.items[0].type"),
        ("plan huge int", p(lambda d: d["mission"]["items"][0].update(command=10 ** 30)), "31 digits"),
        ("plan home 2", p(lambda d: d["mission"].update(plannedHomePosition=[1, 2])), "plannedHomePosition"),
        ("plan deep", b'{"fileType": "Plan", "mission": ' + b"[" * 5000 + b"]" * 5000 + b"}", "deep"),
    ]


def read_mission_items():  # type: ignore[no-untyped-def]
    from tests.helpers.uplink import as_file

    return as_file(rows_a()).items


@pytest.mark.parametrize("case, data, words", _mutations(), ids=[m[0] for m in _mutations()])
def test_bad_file_is_one_line_exit_2_before_any_link(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                   case: str, data: bytes, words: str) -> None:
    f = tmp_path / "bad.waypoints"
    f.write_bytes(data)
    rc = main(["upload", str(f), *NO_LINK])
    err = capsys.readouterr().err
    assert rc == 2, err
    assert "Traceback" not in err and err.count("\n") == 1 and "bad.waypoints" in err
    assert words.lower() in err.lower(), err


@pytest.mark.parametrize("what", ["folder", "fifo", "missing", "dev"])
def test_odd_paths_say_what_they_are(tmp_path: Path, capsys: pytest.CaptureFixture[str], what: str) -> None:
    if what == "folder":
        p = tmp_path
    elif what == "fifo":
        p = tmp_path / "f"
        os.mkfifo(p)
    elif what == "missing":
        p = tmp_path / "nope.waypoints"
    else:
        p = Path("/dev/zero")
    assert main(["upload", str(p), *NO_LINK]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(p) in err
