"""lrta-mav: LRTA* target-sensing path planning for fixed-wing UAVs, turned into MAVLink missions.

The planner core (:mod:`lrta_mav.planner`) implements the tree search of Howlett, McLain &
Goodrich with the semantics of the project's planner contract; the mission, MAVLink and replay
layers build on it.
"""

__version__ = "0.1.0"
