"""The mission layer: mission files (schema, loader, validation) and the planning pipeline.

``plan_mission_file(path)`` is the entry point other stages call (``lrta-mav plan``, ``upload``,
``simulate``); it returns a :class:`PlannedMission` with ``.items``, ``.result`` and
``.scenario``. :func:`lrta_mav.mission.outputs.summary_dict` and ``plan_geometry`` give what the
summary, GeoJSON and KML writers in :mod:`lrta_mav.formats` serialise.
"""

from lrta_mav.mission.loader import load_mission, mission_from_dict
from lrta_mav.mission.pipeline import PlannedMission, plan_mission, plan_mission_file
from lrta_mav.mission.schema import SCHEMA_VERSION, Mission

__all__ = ["SCHEMA_VERSION", "Mission", "PlannedMission", "load_mission", "mission_from_dict",
           "plan_mission", "plan_mission_file"]
