"""Contains all the data models used in inputs/outputs"""

from .allowed import Allowed
from .audio_wav_rate_hz import AudioWavRateHz
from .channel_response_200 import ChannelResponse200
from .field_error import FieldError
from .gate import Gate
from .gate_failure import GateFailure
from .gearbox_config import GearboxConfig
from .gearbox_config_excitation_type_0 import GearboxConfigExcitationType0
from .gearbox_config_excitation_type_0_kind import GearboxConfigExcitationType0Kind
from .gearbox_config_excitation_type_0_orders_item import (
    GearboxConfigExcitationType0OrdersItem,
)
from .gearbox_config_excitation_type_1 import GearboxConfigExcitationType1
from .gearbox_config_excitation_type_1_kind import GearboxConfigExcitationType1Kind
from .gearbox_config_excitation_type_2 import GearboxConfigExcitationType2
from .gearbox_config_excitation_type_2_kind import GearboxConfigExcitationType2Kind
from .gearbox_config_gear_pairs import GearboxConfigGearPairs
from .gearbox_config_gear_pairs_1_st import GearboxConfigGearPairs1St
from .gearbox_config_gear_pairs_1_st_needle_bearing import (
    GearboxConfigGearPairs1StNeedleBearing,
)
from .gearbox_config_gear_pairs_2_nd import GearboxConfigGearPairs2Nd
from .gearbox_config_gear_pairs_2_nd_needle_bearing import (
    GearboxConfigGearPairs2NdNeedleBearing,
)
from .gearbox_config_gear_pairs_3_rd import GearboxConfigGearPairs3Rd
from .gearbox_config_gear_pairs_3_rd_needle_bearing import (
    GearboxConfigGearPairs3RdNeedleBearing,
)
from .gearbox_config_gear_pairs_4_th import GearboxConfigGearPairs4Th
from .gearbox_config_gear_pairs_4_th_needle_bearing import (
    GearboxConfigGearPairs4ThNeedleBearing,
)
from .gearbox_config_gear_pairs_5_th import GearboxConfigGearPairs5Th
from .gearbox_config_gear_pairs_5_th_needle_bearing import (
    GearboxConfigGearPairs5ThNeedleBearing,
)
from .gearbox_config_gear_pairs_6_th import GearboxConfigGearPairs6Th
from .gearbox_config_gear_pairs_6_th_needle_bearing import (
    GearboxConfigGearPairs6ThNeedleBearing,
)
from .gearbox_config_gear_pairs_reverse import GearboxConfigGearPairsReverse
from .gearbox_config_gear_pairs_reverse_needle_bearing import (
    GearboxConfigGearPairsReverseNeedleBearing,
)
from .gearbox_config_input_shaft import GearboxConfigInputShaft
from .gearbox_config_lubricant_type_0 import GearboxConfigLubricantType0
from .gearbox_config_lubricant_type_1 import GearboxConfigLubricantType1
from .gearbox_config_lubricant_type_1_viscosity_temperature import (
    GearboxConfigLubricantType1ViscosityTemperature,
)
from .gearbox_config_lubricant_type_1_viscosity_temperature_points_item import (
    GearboxConfigLubricantType1ViscosityTemperaturePointsItem,
)
from .gearbox_config_modal import GearboxConfigModal
from .gearbox_config_modal_reference_film import GearboxConfigModalReferenceFilm
from .gearbox_config_output_shafts import GearboxConfigOutputShafts
from .gearbox_config_output_shafts_shaft_1 import GearboxConfigOutputShaftsShaft1
from .gearbox_config_output_shafts_shaft_1_bearings_item import (
    GearboxConfigOutputShaftsShaft1BearingsItem,
)
from .gearbox_config_output_shafts_shaft_1_bearings_item_x import (
    GearboxConfigOutputShaftsShaft1BearingsItemX,
)
from .gearbox_config_output_shafts_shaft_1_bearings_item_y import (
    GearboxConfigOutputShaftsShaft1BearingsItemY,
)
from .gearbox_config_output_shafts_shaft_2 import GearboxConfigOutputShaftsShaft2
from .gearbox_config_output_shafts_shaft_2_bearings_item import (
    GearboxConfigOutputShaftsShaft2BearingsItem,
)
from .gearbox_config_output_shafts_shaft_2_bearings_item_x import (
    GearboxConfigOutputShaftsShaft2BearingsItemX,
)
from .gearbox_config_output_shafts_shaft_2_bearings_item_y import (
    GearboxConfigOutputShaftsShaft2BearingsItemY,
)
from .gearbox_config_physics import GearboxConfigPhysics
from .gearbox_config_physics_contact_length import GearboxConfigPhysicsContactLength
from .gearbox_config_physics_friction_arm import GearboxConfigPhysicsFrictionArm
from .gearbox_config_physics_squeeze_load import GearboxConfigPhysicsSqueezeLoad
from .gearbox_config_simulation import GearboxConfigSimulation
from .gearbox_config_simulation_integrator import GearboxConfigSimulationIntegrator
from .health import Health
from .impacts_response_200 import ImpactsResponse200
from .links import Links
from .modal_response_200 import ModalResponse200
from .openapi_json_response_200 import OpenapiJsonResponse200
from .presets_response_200_item import PresetsResponse200Item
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
from .study_request_type_0_kind import StudyRequestType0Kind
from .study_request_type_0_parameters_item_type_0 import (
    StudyRequestType0ParametersItemType0,
)
from .study_request_type_0_parameters_item_type_1 import (
    StudyRequestType0ParametersItemType1,
)
from .study_request_type_1_kind import StudyRequestType1Kind
from .study_request_type_1_parameters_item_distribution_type_0_uniform import (
    StudyRequestType1ParametersItemDistributionType0Uniform,
)
from .study_request_type_1_parameters_item_distribution_type_1_normal import (
    StudyRequestType1ParametersItemDistributionType1Normal,
)
from .study_request_type_1_parameters_item_distribution_type_2_tolerance import (
    StudyRequestType1ParametersItemDistributionType2Tolerance,
)
from .study_request_type_1_sampling import StudyRequestType1Sampling
from .study_spec import StudySpec
from .study_summary import StudySummary
from .time_frequency_response_200 import TimeFrequencyResponse200
from .time_frequency_transform import TimeFrequencyTransform

__all__ = (
    "Allowed",
    "AudioWavRateHz",
    "ChannelResponse200",
    "FieldError",
    "Gate",
    "GateFailure",
    "GearboxConfig",
    "GearboxConfigExcitationType0",
    "GearboxConfigExcitationType0Kind",
    "GearboxConfigExcitationType0OrdersItem",
    "GearboxConfigExcitationType1",
    "GearboxConfigExcitationType1Kind",
    "GearboxConfigExcitationType2",
    "GearboxConfigExcitationType2Kind",
    "GearboxConfigGearPairs",
    "GearboxConfigGearPairs1St",
    "GearboxConfigGearPairs1StNeedleBearing",
    "GearboxConfigGearPairs2Nd",
    "GearboxConfigGearPairs2NdNeedleBearing",
    "GearboxConfigGearPairs3Rd",
    "GearboxConfigGearPairs3RdNeedleBearing",
    "GearboxConfigGearPairs4Th",
    "GearboxConfigGearPairs4ThNeedleBearing",
    "GearboxConfigGearPairs5Th",
    "GearboxConfigGearPairs5ThNeedleBearing",
    "GearboxConfigGearPairs6Th",
    "GearboxConfigGearPairs6ThNeedleBearing",
    "GearboxConfigGearPairsReverse",
    "GearboxConfigGearPairsReverseNeedleBearing",
    "GearboxConfigInputShaft",
    "GearboxConfigLubricantType0",
    "GearboxConfigLubricantType1",
    "GearboxConfigLubricantType1ViscosityTemperature",
    "GearboxConfigLubricantType1ViscosityTemperaturePointsItem",
    "GearboxConfigModal",
    "GearboxConfigModalReferenceFilm",
    "GearboxConfigOutputShafts",
    "GearboxConfigOutputShaftsShaft1",
    "GearboxConfigOutputShaftsShaft1BearingsItem",
    "GearboxConfigOutputShaftsShaft1BearingsItemX",
    "GearboxConfigOutputShaftsShaft1BearingsItemY",
    "GearboxConfigOutputShaftsShaft2",
    "GearboxConfigOutputShaftsShaft2BearingsItem",
    "GearboxConfigOutputShaftsShaft2BearingsItemX",
    "GearboxConfigOutputShaftsShaft2BearingsItemY",
    "GearboxConfigPhysics",
    "GearboxConfigPhysicsContactLength",
    "GearboxConfigPhysicsFrictionArm",
    "GearboxConfigPhysicsSqueezeLoad",
    "GearboxConfigSimulation",
    "GearboxConfigSimulationIntegrator",
    "Health",
    "ImpactsResponse200",
    "Links",
    "ModalResponse200",
    "OpenapiJsonResponse200",
    "PresetsResponse200Item",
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
    "StudyRequestType0Kind",
    "StudyRequestType0ParametersItemType0",
    "StudyRequestType0ParametersItemType1",
    "StudyRequestType1Kind",
    "StudyRequestType1ParametersItemDistributionType0Uniform",
    "StudyRequestType1ParametersItemDistributionType1Normal",
    "StudyRequestType1ParametersItemDistributionType2Tolerance",
    "StudyRequestType1Sampling",
    "StudySpec",
    "StudySummary",
    "TimeFrequencyResponse200",
    "TimeFrequencyTransform",
)
