"""Compare a mission read back from the vehicle with the one sent (in the vehicle's stored space).

The comparison itself lives in :func:`lrta_mav.autopilots.compare` (the one home of what each
autopilot stores); this module keeps the uploader's older entry point.
"""

from __future__ import annotations

from collections.abc import Sequence

from lrta_mav.autopilots import ARDUPILOT, GENERIC, Profile, compare
from lrta_mav.items import MissionItem


def compare_missions(sent: Sequence[MissionItem], got: Sequence[MissionItem], *, ardupilot: bool | None = None,
                     profile: Profile | None = None) -> tuple[list[str], list[str]]:
    """``(diffs, normalised)`` between ``sent`` and ``got`` for ``profile`` (or ArduPilot / generic)."""
    prof = profile or (ARDUPILOT if ardupilot else GENERIC)
    cmp = compare(prof, sent, got)
    return list(cmp.diffs), list(cmp.normalised)
