"""Compare a mission read back from the vehicle with the one sent.

Fields are compared as the wire carries them: lat/lon as degE7 integers, params and altitude as
float32. Tolerated, for ArduPilot only, exactly what the recorded ArduPlane 4.6 read-back does
(``sitl_fixtures/protocol/download_ok.json``) and nothing else:

* item 0 (home): latitude, longitude and altitude replaced by the vehicle's real home, and its
  ``current`` flag cleared;
* ``NAV_RETURN_TO_LAUNCH`` items come back with frame 0.
"""

from __future__ import annotations

from collections.abc import Sequence

from lrta_mav.items import MAV_CMD_NAV_RETURN_TO_LAUNCH, MissionItem
from lrta_mav.uplink.convert import deg_to_e7, f32


def _wire(it: MissionItem) -> dict[str, float | int]:
    return {
        "command": it.command, "frame": it.frame, "current": it.current,
        "autocontinue": it.autocontinue, "param1": f32(it.param1), "param2": f32(it.param2),
        "param3": f32(it.param3), "param4": f32(it.param4), "lat": deg_to_e7(it.lat_deg),
        "lon": deg_to_e7(it.lon_deg), "alt": f32(it.alt_m),
    }


def compare_missions(sent: Sequence[MissionItem], got: Sequence[MissionItem], *,
                     ardupilot: bool) -> tuple[list[str], list[str]]:
    """Differences between ``sent`` and ``got``.

    Parameters
    ----------
    sent, got : sequence of MissionItem
        What was uploaded and what was read back.
    ardupilot : bool
        Apply ArduPilot's read-back normalisations (see module docstring).

    Returns
    -------
    diffs : list of str
        One line per difference that is not tolerated (empty = equal).
    tolerated : list of str
        One line per tolerated normalisation that was seen.
    """
    diffs: list[str] = []
    tolerated: list[str] = []
    if len(sent) != len(got):
        diffs.append(f"item count: sent {len(sent)}, read back {len(got)}")
    for a, b in zip(sent, got, strict=False):
        wa, wb = _wire(a), _wire(b)
        for key, va in wa.items():
            vb = wb[key]
            if va == vb:
                continue
            if ardupilot and a.seq == 0 and key in ("lat", "lon", "alt", "current"):
                if key == "current" and vb != 0:
                    diffs.append(f"item 0 current: sent {va}, read back {vb}")
                    continue
                tolerated.append(f"item 0 {key}: {va} -> {vb} (home replaced by the vehicle)")
                continue
            if (ardupilot and key == "frame" and a.command == MAV_CMD_NAV_RETURN_TO_LAUNCH
                    and vb == 0):
                tolerated.append(f"item {a.seq} RTL frame {va} -> 0")
                continue
            diffs.append(f"item {a.seq} {key}: sent {va}, read back {vb}")
    return diffs, tolerated
