"""The flight model against recorded ArduPlane SITL flights (fixtures: sitl_fixtures/flights)."""

from __future__ import annotations

import math

import pytest

from lrta_mav.sim.calibration import compare_recording
from tests.sim.helpers import FIXTURES

RECORDINGS = ["arc_roll65_wprad90", "arc_roll45_wprad30", "arc_roll45_wprad90", "circ_p15", "turns_p10",
              "wind5_p15"]


@pytest.mark.parametrize("name", RECORDINGS)
def test_model_matches_arduplane_arc_by_arc(name: str) -> None:
    rows = compare_recording(FIXTURES, name)
    assert len(rows) >= 4
    for c in rows:
        label = f"{name} arc {c.model.spec.entry_seq}-{c.model.spec.last_seq}"
        assert c.model.reached, label
        if c.ref_cut:
            assert c.model.cut, f"{label}: ArduPlane cut it, the model flew {c.model.turn_deg:.0f} deg"
        else:
            assert not c.model.cut, label
            assert abs(c.radius_error) <= 0.10, (
                f"{label}: model {c.model.mean_radius_m:.1f} m vs ArduPlane {c.ref_mean_radius_m:.1f} m")


def test_fixtures_hold_both_cut_and_flown_arcs() -> None:
    rows = [c for n in ("arc_roll65_wprad90", "arc_roll45_wprad90") for c in compare_recording(FIXTURES, n)]
    assert sum(c.ref_cut for c in rows) == 3
    assert sum(not c.ref_cut for c in rows) == 5
    assert all(math.isnan(c.radius_error) for c in rows if c.ref_cut)
