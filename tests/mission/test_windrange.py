"""A wind known only roughly (issue 12 part 2, ``--wind-margin``): the winds flown across the range,
the plan checked and planned again in them, the file fields and the command-line option."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.mission import PlannedMission, load_mission, plan_mission
from lrta_mav.mission import pipeline as pipeline_mod
from lrta_mav.mission.loader import mission_from_dict
from lrta_mav.mission.schema import MissionWind
from lrta_mav.mission.windrange import DIRECTION_STEP_DEG, WindCase, range_winds

ROOT = Path(__file__).resolve().parents[2]
WINDY = ROOT / "missions" / "three_targets_wind.yaml"


def _windy_dict(**wind: Any) -> dict[str, Any]:
    import yaml

    d = yaml.safe_load(WINDY.read_text())
    d["wind"] = {**d["wind"], **wind}
    return d


def test_range_winds_cover_the_range_at_the_step_and_leave_out_the_nominal_wind() -> None:
    w = MissionWind(10.0, 0.0, direction_margin_deg=30.0, speed_margin_m_s=2.0)
    winds = range_winds(w)
    dirs = sorted({d for _, d in winds})
    assert dirs == [0.0, 15.0, 30.0, 330.0, 345.0]
    assert sorted({s for s, _ in winds}) == [8.0, 10.0, 12.0]
    assert len(winds) == 5 * 3 - 1 and (10.0, 0.0) not in winds
    # a margin that is not a multiple of the step: spacing at most the step, both ends flown
    d2 = sorted([0.0] + [math.remainder(d - 100.0, 360.0) for _, d in range_winds(MissionWind(5.0, 100.0, 20.0, 0.0))])
    assert d2[0] == pytest.approx(-20.0) and d2[-1] == pytest.approx(20.0)
    assert max(b - a for a, b in zip(d2, d2[1:], strict=False)) <= DIRECTION_STEP_DEG + 1e-9
    # still air with a speed margin: the direction is unknown, every 15 deg round the compass
    calm = range_winds(MissionWind(0.0, 0.0, 0.0, 4.0))
    assert len(calm) == 24 and {s for s, _ in calm} == {4.0}
    # a speed range reaching 0 flies still air once; a full-circle margin does not fly 180 twice
    assert sum(1 for s, _ in range_winds(MissionWind(3.0, 0.0, 0.0, 5.0)) if s == 0.0) == 1
    full = range_winds(MissionWind(10.0, 90.0, 180.0, 0.0))
    assert len(full) == len({round(d % 360.0, 6) for _, d in full}) == 23
    assert range_winds(MissionWind(10.0, 0.0)) == ()


def test_the_file_fields_and_their_ranges() -> None:
    m = mission_from_dict(_windy_dict(direction_margin_deg=20, speed_margin_m_s=3), "x.yaml")
    assert (m.wind.direction_margin_deg, m.wind.speed_margin_m_s) == (20.0, 3.0)
    for bad, field in (({"direction_margin_deg": 181}, "wind.direction_margin_deg"),
                       ({"direction_margin_deg": -1}, "wind.direction_margin_deg"),
                       ({"speed_margin_m_s": 21}, "wind.speed_margin_m_s"),
                       ({"speed_margin_m_s": "3"}, "wind.speed_margin_m_s")):
        with pytest.raises(InputError, match=field.replace(".", r"\.")):
            mission_from_dict(_windy_dict(**bad), "x.yaml")


def test_a_target_missed_in_the_range_is_planned_again(monkeypatch: pytest.MonkeyPatch,
                                                       planned_examples: dict[str, PlannedMission]) -> None:
    """The first attempt's range flights miss T1 by 2 m: the plan is made again with the footprint
    shrunk by more than that, as for a target the nominal flight misses."""
    calls: list[int] = []

    def fake_fly_range(items: Any, cfg: Any, frame: Any, window: Any, targets_m: Any, *a: Any) -> tuple[WindCase, ...]:
        calls.append(len(targets_m))
        first = len(calls) == 1
        return (WindCase(10.0, 20.0, tuple(-2.0 if first and i == 0 else 8.0 for i in range(len(targets_m)))),)

    monkeypatch.setattr(pipeline_mod, "fly_range", fake_fly_range)
    m = load_mission(WINDY)
    m = replace(m, wind=replace(m.wind, direction_margin_deg=20.0))
    base = planned_examples[WINDY.name]  # the same file planned for its nominal wind only
    assert base.mission.wind.direction_margin_deg == 0.0 and not base.wind_range
    pm = plan_mission(m)
    assert len(calls) >= 2
    assert any("missed T1 in the wind range by up to 2.0 m" in n for n in pm.notes), pm.notes
    assert pm.planning_margin_m >= base.planning_margin_m + 3.0 - 1e-9
    assert pm.wind_range and all(c.smallest_margin_m == 8.0 for c in pm.wind_range)
    assert any("every target seen in each" in n for n in pm.notes)


def test_plan_with_a_wind_margin_flies_the_range_and_writes_it(tmp_path: Path,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "o"
    code = main(["plan", str(WINDY), "-o", str(out), "--wind-margin", "15"])
    report = capsys.readouterr().out
    assert code == 0
    s = json.loads((out / "three_targets_wind.summary.json").read_text())
    flights = s["wind"]["range_flights"]
    assert sorted(f["from_deg"] for f in flights) == [15.0, 345.0] and {f["speed_m_s"] for f in flights} == {10.0}
    assert s["wind"]["direction_margin_deg"] == 15.0
    missed = sorted({t for f in flights for t, v in f["margins_m"].items() if v < 0.0})
    line = next(n for n in s["notes"] if n.startswith("wind range"))
    assert line in report
    if missed:  # what the range misses is said, target by target
        assert all(t in line for t in missed) and "missed in some" in line
    else:
        assert "every target seen in each" in line


@pytest.mark.parametrize("value, says", [("abc", "DEG or DEG,M_S"), ("10,2,3", "DEG or DEG,M_S"),
                                         ("200", "wind.direction_margin_deg"), ("10,-1", "wind.speed_margin_m_s"),
                                         ("nan", "wind.direction_margin_deg")])
def test_a_bad_wind_margin_is_refused_naming_the_option(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                                         value: str, says: str) -> None:
    out = tmp_path / "o"
    code = main(["plan", str(WINDY), "-o", str(out), "--wind-margin", value])
    err = capsys.readouterr().err
    assert code == 2
    assert "--wind-margin" in err and says in err and "Traceback" not in err
    assert not out.exists()
