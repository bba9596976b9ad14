"""``mock-autopilot --fly`` flies with the mission's vehicle/guidance settings, or explicit ones."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import pytest

from lrta_mav.cli import main
from lrta_mav.errors import InputError
from lrta_mav.mission import load_mission, plan_mission_file
from lrta_mav.mission.files import load_sim_mission, mission_of_planned
from lrta_mav.mission.flightmodel import mission_config, mission_file_config
from lrta_mav.mock.autopilot import MockAutopilot
from lrta_mav.mock.flight import attach_flight, flight_settings
from lrta_mav.sim.config import SimConfig
from lrta_mav.sim.run import simulate
from lrta_mav.sim.telemetry import write_tlog
from lrta_mav.telemetry.tlog import read_tlog
from lrta_mav.uplink import upload_mission
from tests.helpers.uplink import MOCK_SCALE

ROOT = Path(__file__).resolve().parents[2]
CAMERA = ROOT / "missions" / "camera_survey.yaml"
THREE = ROOT / "missions" / "three_targets.yaml"


@pytest.mark.parametrize("path", [CAMERA, THREE])
def test_settings_come_from_the_mission_file(path: Path) -> None:
    m = load_mission(path)
    cfg = flight_settings(mission_file_config(path))
    assert cfg.guidance.airspeed_cruise_m_s == m.vehicle.airspeed_m_s
    assert cfg.aircraft.airspeed_m_s == pytest.approx(m.vehicle.airspeed_m_s * cfg.aircraft.tas_ratio)
    assert cfg.guidance.roll_limit_deg == m.vehicle.bank_limit_deg
    assert cfg.guidance.navl1_period_s == m.guidance.navl1_period_s
    assert cfg.guidance.navl1_damping == m.guidance.navl1_damping
    assert cfg.guidance.wp_radius_m == m.guidance.wp_radius_m
    # exactly what `lrta-mav simulate MISSION.yaml` flies with, but for the RTL circle that the
    # plan chooses (RTL_RADIUS, PlannedMission.guidance)
    sim = load_sim_mission(path).config
    assert replace(cfg, guidance=replace(cfg.guidance, rtl_radius_m=sim.guidance.rtl_radius_m)) == sim
    # and not the model's defaults (the examples were chosen with SITL's settings)
    assert cfg != SimConfig()


def test_explicit_values_override_the_file_and_the_defaults() -> None:
    cfg = flight_settings(mission_file_config(CAMERA), airspeed_m_s=25.0, navl1_period_s=12.0)
    m = load_mission(CAMERA)
    assert (cfg.aircraft.airspeed_m_s, cfg.guidance.navl1_period_s) == (25.0, 12.0)
    assert cfg.guidance.wp_radius_m == m.guidance.wp_radius_m  # not overridden: from the file
    d = flight_settings(roll_limit_deg=30.0, wp_radius_m=0.0)
    assert (d.guidance.roll_limit_deg, d.guidance.wp_radius_m) == (30.0, 0.0)
    assert d.guidance.navl1_period_s == SimConfig().guidance.navl1_period_s


@pytest.mark.parametrize("kw, option", [({"airspeed_m_s": 0.0}, "--airspeed"),
                                        ({"roll_limit_deg": 89.0}, "--roll-limit"),
                                        ({"navl1_period_s": float("nan")}, "--navl1-period"),
                                        ({"wp_radius_m": -1.0}, "--wp-radius")])
def test_bad_values_name_the_parameter_and_the_command_names_the_option(kw: dict[str, float],
                                                                        option: str) -> None:
    # the library names its own parameter, never a command-line option (issue 11) ...
    with pytest.raises(InputError) as ei:
        flight_settings(**kw)  # type: ignore[arg-type]
    assert next(iter(kw)) in str(ei.value) and "--" not in str(ei.value)
    # ... and the command translates it to its option
    from lrta_mav.commands.mock_autopilot import _as_option

    assert option in str(_as_option(ei.value))


def test_bad_mission_file_names_file_and_field(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(CAMERA.read_text().replace("airspeed_m_s: 18", "airspeed_m_s: -18"))
    with pytest.raises(InputError) as ei:
        mission_file_config(bad)
    assert "bad.yaml" in str(ei.value) and "vehicle.airspeed_m_s" in str(ei.value)
    with pytest.raises(InputError, match="mission YAML"):
        mission_file_config(ROOT / "sitl_fixtures" / "flights" / "arc_roll65_wprad90.waypoints")


def test_attach_flight_keeps_the_settings_and_sets_the_wind() -> None:
    mock = MockAutopilot("udpin:127.0.0.1:0")
    try:
        f = attach_flight(mock, speedup=5.0, wind_speed_m_s=5.0, wind_from_deg=270.0,
                          config=flight_settings(mission_file_config(CAMERA)))
        assert f.config.guidance.navl1_period_s == load_mission(CAMERA).guidance.navl1_period_s
        assert (f.config.wind.speed_m_s, f.config.wind.from_deg) == (5.0, 270.0)
    finally:
        mock.transport.close()


@pytest.mark.parametrize("argv, words", [
    (["--mission", str(CAMERA)], "add --fly"),
    (["--airspeed", "20"], "--airspeed"),
    (["--fly", "--navl1-period", "-3"], "--navl1-period"),
    (["--fly", "--mission", str(CAMERA), "--mission", str(THREE)], "at most one mission YAML"),
])
def test_cli_rejects_bad_fly_options(argv: list[str], words: str, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["mock-autopilot", "--listen", "udpin:127.0.0.1:0", *argv]) == 2
    err = capsys.readouterr().err
    assert words in err and err.strip().count("\n") == 0


def test_cli_flies_the_upload_with_the_mission_settings(tmp_path: Path) -> None:
    """The real command: --fly --mission camera_survey.yaml; upload; the vehicle's log is the
    flight ``simulate`` makes of the same mission file, not the one at the model's defaults."""
    record = tmp_path / "vehicle.tlog"
    proc = subprocess.Popen([sys.executable, "-m", "lrta_mav", "mock-autopilot", "--listen", "udpin:127.0.0.1:0",
                             "--fly", "--mission", str(CAMERA), "--speedup", "100", "--record", str(record)],
                            stderr=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        assert proc.stderr is not None
        line = proc.stderr.readline()
        port = int(line.split("bound to 127.0.0.1:")[1].split(")")[0])
        settings_line = proc.stderr.readline()
        m = load_mission(CAMERA)
        assert f"from {CAMERA}" in settings_line
        assert f"NAVL1_PERIOD {m.guidance.navl1_period_s:g} s" in settings_line
        assert f"airspeed {m.vehicle.airspeed_m_s:g} m/s" in settings_line
        pm = plan_mission_file(CAMERA)
        assert upload_mission(f"udpout:127.0.0.1:{port}", mission_of_planned(pm)).verified
        deadline = time.monotonic() + 60.0
        while not record.exists() and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.2)
        assert record.exists()
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.wait(timeout=10)
    flown = read_tlog(record)
    ref = tmp_path / "ref.tlog"
    write_tlog(ref, simulate(pm.items, mission_config(pm.mission, guidance=pm.guidance)))  # as load_sim_mission
    dflt = tmp_path / "default.tlog"
    write_tlog(dflt, simulate(pm.items, SimConfig()))
    want, other = read_tlog(ref), read_tlog(dflt)
    # the same model with the same settings: the same flight (to the telemetry sample)
    assert abs(flown.duration_s() - want.duration_s()) <= 0.2
    assert [s for _k, _t, s in flown.reached] == [s for _k, _t, s in want.reached]
    assert abs(flown.duration_s() - other.duration_s()) > 5.0


def test_parameters_written_by_upload_take_effect_in_the_next_flight(tmp_path: Path) -> None:
    """``upload --set-params`` writes the plan's RTL_RADIUS (and the guidance it was planned for):
    the mock flies the next flight with them, as ArduPlane does, so it flies what ``simulate``
    flies. Before, the mock kept its ``--mission`` settings and circled home at WP_LOITER_RAD."""
    mock = MockAutopilot("udpin:127.0.0.1:0", time_scale=MOCK_SCALE)
    mock.start()
    try:
        assert mock.address is not None
        f = attach_flight(mock, config=flight_settings(mission_file_config(THREE)), autostart_s=1e9)
        planned = load_sim_mission(THREE).config  # simulate's settings: the plan's RTL circle
        assert planned.guidance.rtl_radius_m and f.flight_config() != planned
        url = f"udpout:127.0.0.1:{mock.address[1]}"
        assert main(["upload", str(THREE), "--connect", url, "--backup", str(tmp_path / "b.waypoints"),
                     "--set-params", "--timeout", "0.03", "--heartbeat-timeout", "2", "-q"]) == 0
        assert ("RTL_RADIUS", planned.guidance.rtl_radius_m) in mock.param_sets
        assert f.flight_config() == planned
        f.fly()
        assert f.simulator is not None and f.simulator.config == planned
    finally:
        mock.stop()
