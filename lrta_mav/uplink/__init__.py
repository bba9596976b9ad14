"""Ground-station side of the MAVLink mission protocol: upload, download, clear.

Public API: :func:`upload_mission`, :func:`download_mission`, :func:`clear_mission`,
:class:`UploadReport`, :class:`Timing`, :class:`CancelToken` and the errors of
:mod:`lrta_mav.uplink.errors`.
"""

from lrta_mav.uplink.api import (
    Backup,
    Download,
    UploadReport,
    clear_mission,
    download_mission,
    open_session,
    upload_mission,
)
from lrta_mav.uplink.cancel import CancelToken
from lrta_mav.uplink.errors import (
    Interrupted,
    LinkError,
    MissionError,
    MissionProtocolError,
    MissionResultError,
    MissionTimeoutError,
    MixedMissionError,
    ParameterError,
    VerificationError,
)
from lrta_mav.uplink.results import result_message, result_name
from lrta_mav.uplink.timing import Timing

__all__ = [
    "Backup", "CancelToken", "Download", "Interrupted", "LinkError", "MissionError", "MissionProtocolError",
    "MissionResultError", "MissionTimeoutError", "MixedMissionError", "ParameterError", "Timing", "UploadReport",
    "VerificationError", "clear_mission", "download_mission", "open_session", "result_message", "result_name",
    "upload_mission",
]
