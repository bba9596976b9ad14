"""A mock autopilot: the vehicle side of the MAVLink mission protocol, with fault injection.

See :class:`lrta_mav.mock.autopilot.MockAutopilot` (and its docstring for the extension point
a flight model uses: ``mission``, ``send(msg)``, ``add_tick``, ``add_handler``).
"""

from lrta_mav.mock.autopilot import ARDUPILOT, GENERIC, PERSONALITIES, PX4, MockAutopilot, Personality
from lrta_mav.mock.faults import MOCKLINK_MODES, Faults, LinkFaults, parse_fault

__all__ = ["ARDUPILOT", "GENERIC", "MOCKLINK_MODES", "PERSONALITIES", "PX4", "Faults", "LinkFaults", "MockAutopilot",
           "Personality", "parse_fault"]
