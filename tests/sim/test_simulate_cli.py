"""``lrta-mav simulate`` on a .waypoints file with overrides, as a console command."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from lrta_mav.telemetry.tlog import read_tlog
from tests.sim.helpers import FIXTURES


def test_simulate_waypoints_with_overrides_and_wind(tmp_path: Path) -> None:
    out = tmp_path / "f.tlog"
    r = subprocess.run([sys.executable, "-m", "lrta_mav", "simulate", str(FIXTURES / "arc_roll45_wprad30.waypoints"),
                        "--out", str(out), "--navl1-period", "10", "--wp-radius", "30", "--roll-limit", "45",
                        "--airspeed", "23.6", "--wind-speed", "5", "--wind-from", "630", "--dynamics", "point_mass",
                        "--json"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["kind"] == "waypoints" and info["end"] == "rtl"
    assert info["navl1_period_s"] == 10.0 and info["wind"] == {"speed_m_s": 5.0, "from_deg": 270.0}
    assert info["dynamics"] == "point_mass"
    assert info["items_reached"] == 53  # takeoff + 52 waypoints, as ArduPlane reported in the recording
    tr = read_tlog(out)
    assert tr.warnings == [] and tr.n_samples == info["samples"]
    assert [s for _k, _t, s in tr.reached] == list(range(1, 54))


def test_simulate_flies_the_sitl_plane_port_by_default(tmp_path: Path) -> None:
    """No ``--dynamics``: the prediction model, the port of SITL's plane physics
    (``lrta_mav.sim.config.PREDICTION_DYNAMICS``); the point mass only when asked for (above)."""
    out = tmp_path / "f.tlog"
    r = subprocess.run([sys.executable, "-m", "lrta_mav", "simulate", str(FIXTURES / "arc_roll45_wprad30.waypoints"),
                        "--out", str(out), "--navl1-period", "10", "--wp-radius", "30", "--roll-limit", "45",
                        "--airspeed", "23.6", "--json"],
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    info = json.loads(r.stdout)
    assert info["dynamics"] == "sitl_plane" and info["end"] == "rtl"
    assert info["items_reached"] == 53  # as ArduPlane in the recording


def test_simulate_stops_at_max_time_with_a_warning(tmp_path: Path) -> None:
    out = tmp_path / "short.tlog"
    r = subprocess.run([sys.executable, "-m", "lrta_mav", "simulate", str(FIXTURES / "arc_roll45_wprad30.waypoints"),
                        "--out", str(out), "--max-time", "30"], capture_output=True, text=True, timeout=120)
    assert r.returncode == 0
    assert "stopped at --max-time 30" in r.stderr
    assert read_tlog(out).duration_s() <= 30.5


def test_a_bad_output_path_fails_before_the_flight(tmp_path: Path, monkeypatch, capsys) -> None:
    """``-o`` into a folder that cannot take files: exit 2 naming ``--out``, and no flight flown."""
    import lrta_mav.sim.run
    from lrta_mav.cli import main

    def never(*_a: object, **_k: object) -> None:
        raise AssertionError("the flight ran before the output path was checked")

    monkeypatch.setattr(lrta_mav.sim.run, "simulate", never)
    code = main(["simulate", str(FIXTURES / "arc_roll45_wprad30.waypoints"), "-o", "/proc/x.tlog"])
    assert code == 2 and "--out" in capsys.readouterr().err


def test_an_airspeed_the_sitl_plane_cannot_fly_falls_back_to_the_point_mass(tmp_path: Path) -> None:
    """35 m/s: SITL's plane has no trim there (throttle above 1). By default simulate says so and
    flies the point mass; asked for the port by name, it fails with one line and writes nothing."""
    out = tmp_path / "f.tlog"
    base = [sys.executable, "-m", "lrta_mav", "simulate", str(FIXTURES / "arc_roll45_wprad30.waypoints"),
            "--out", str(out), "--airspeed", "35", "--max-time", "120"]
    r = subprocess.run([*base, "--json"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["dynamics"] == "point_mass"
    assert "cannot fly 35 m/s" in r.stderr and "flying the point mass instead" in r.stderr
    assert out.exists()
    out.unlink()
    r = subprocess.run([*base, "--dynamics", "sitl_plane"], capture_output=True, text=True, timeout=300)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "cannot fly 35 m/s" in r.stderr
    assert not out.exists()
