"""The turn-radius rule against the recorded ArduPlane SITL calibration circles."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import pytest

from lrta_mav.guidance import GRAVITY_M_S2 as G_M_S2
from lrta_mav.mission.schema import Guidance, Vehicle
from lrta_mav.mission.turnradius import (
    BANK_FLOOR_FACTOR,
    GUIDANCE_FLOOR_FACTOR,
    flown_radius_m,
    l1_distance_m,
    planning_turn_radius,
)

DATA = Path(__file__).parent / "data" / "arc_calibration_circles.csv"


def _rows() -> list[dict[str, str]]:
    with DATA.open() as f:
        return list(csv.DictReader(f))


def _bank_floor(gs: float) -> float:
    return BANK_FLOOR_FACTOR * gs * gs / (G_M_S2 * math.tan(math.radians(45.0)))


def test_data_present() -> None:
    assert len(_rows()) == 30


def test_model_predicts_flown_radius_15deg() -> None:
    # r (r - R) = L1^2 / 2 for circles above the bank floor (the calibration's fit set)
    checked = 0
    for r in _rows():
        if r["spacing_deg"] != "15":
            continue
        gs, big_r = float(r["ground_speed_m_s"]), float(r["R_m"])
        if big_r < _bank_floor(gs):  # bank-limited circles are not described by the L1 model
            continue
        l1 = l1_distance_m(Guidance(float(r["navl1_period"]), 0.75), gs)
        assert flown_radius_m(big_r, l1) == pytest.approx(float(r["r_flown_m"]), abs=2.0), r
        checked += 1
    assert checked == 10


@pytest.mark.parametrize("spacing", ["15", "30"])
def test_floors_separate_passed_from_failed_circles(spacing: str) -> None:
    # every recorded circle at or above both floors flew within 10 % (ok); every one below failed
    for r in _rows():
        if r["spacing_deg"] != spacing:
            continue
        gs, big_r = float(r["ground_speed_m_s"]), float(r["R_m"])
        l1 = l1_distance_m(Guidance(float(r["navl1_period"]), 0.75), gs)
        predicted_ok = big_r >= GUIDANCE_FLOOR_FACTOR * l1 and big_r >= _bank_floor(gs)
        assert predicted_ok == (r["ok"] == "yes"), r


def test_guidance_floor_binds_at_sitl_defaults() -> None:
    t = planning_turn_radius(Vehicle(22.0, 45.0, None, 0.1), Guidance(15.0, 0.75, 50.0))
    assert t.binding == "guidance"
    assert t.l1_m == pytest.approx(0.75 * 15 * 22 / math.pi)
    assert t.guidance_floor_m == pytest.approx(2.132 * t.l1_m, rel=1e-3)
    assert t.radius_m == pytest.approx(1.1 * t.guidance_floor_m)
    assert t.bank_radius_m == pytest.approx(22.0 ** 2 / 9.80665)
    assert t.radius_m > 3 * t.bank_radius_m  # the plain bank-limited radius would be far too tight
    assert t.expected_flown_radius_m <= 1.1 * t.radius_m
    assert any("NAVL1_PERIOD" in s for s in t.suggestions)


def test_airframe_floor_binds_with_short_l1() -> None:
    t = planning_turn_radius(Vehicle(25.0, 30.0, None, 0.0), Guidance(7.0, 0.75, 50.0))
    assert t.binding == "airframe"
    assert t.radius_m == pytest.approx(1.5 * 25.0 ** 2 / (9.80665 * math.tan(math.radians(30))))
    assert any("ROLL_LIMIT_DEG" in s for s in t.suggestions)


def test_min_turn_radius_and_wind() -> None:
    calm = planning_turn_radius(Vehicle(20.0, None, 300.0, 0.0), Guidance(15.0, 0.75, 50.0))
    assert calm.binding == "airframe" and calm.radius_m == 300.0
    windy = planning_turn_radius(Vehicle(20.0, 45.0, None, 0.0, wind_m_s=8.0), Guidance(15.0, 0.75, 50.0))
    assert windy.ground_speed_m_s == 28.0
    assert windy.l1_m == pytest.approx(0.75 * 15 * 28.0 / math.pi)
