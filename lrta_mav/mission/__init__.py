"""The mission layer: mission files (schema, loader, validation) and the planning pipeline.

``plan_mission_file(path)`` is the entry point other stages call (``lrta-mav plan``, ``upload``,
``simulate``); it returns a :class:`PlannedMission` with ``.items``, ``.summary``, ``.result``
and ``.scenario``.
"""

from lrta_mav.mission.loader import load_mission, mission_from_dict
from lrta_mav.mission.pipeline import PlannedMission, plan_mission, plan_mission_file
from lrta_mav.mission.schema import SCHEMA_VERSION, Mission

__all__ = ["SCHEMA_VERSION", "Mission", "PlannedMission", "load_mission", "mission_from_dict",
           "plan_mission", "plan_mission_file"]
