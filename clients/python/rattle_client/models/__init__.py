"""Contains all the data models used in inputs/outputs"""

from .channel_response_200 import ChannelResponse200
from .field_error import FieldError
from .gate import Gate
from .gate_failure import GateFailure
from .gearbox_config import GearboxConfig
from .health import Health
from .links import Links
from .modal_response_200 import ModalResponse200
from .openapi_json_response_200 import OpenapiJsonResponse200
from .presets_response_200 import PresetsResponse200
from .problem import Problem
from .progress import Progress
from .result_summary import ResultSummary
from .simulation import Simulation
from .simulation_config_type_0 import SimulationConfigType0
from .simulation_list import SimulationList
from .status import Status
from .study import Study
from .study_member import StudyMember
from .study_member_metrics_type_0 import StudyMemberMetricsType0
from .study_member_parameters import StudyMemberParameters
from .study_spec import StudySpec
from .study_summary import StudySummary
from .submit_body import SubmitBody

__all__ = (
    "ChannelResponse200",
    "FieldError",
    "Gate",
    "GateFailure",
    "GearboxConfig",
    "Health",
    "Links",
    "ModalResponse200",
    "OpenapiJsonResponse200",
    "PresetsResponse200",
    "Problem",
    "Progress",
    "ResultSummary",
    "Simulation",
    "SimulationConfigType0",
    "SimulationList",
    "Status",
    "Study",
    "StudyMember",
    "StudyMemberMetricsType0",
    "StudyMemberParameters",
    "StudySpec",
    "StudySummary",
    "SubmitBody",
)
