"""The kinematics configuration (``config/kinematics.yaml``) for programs other than the kinematics node.

The file is a ROS params file. Its ``/**`` section holds ``kinematic_model``, the one switch every
node that computes kinematics follows (they are all started with this file as well as their own);
its ``/**/kinematics`` section holds the joint limits and the chain's lengths. The bridge, the
sequencer's dry run, the structural model and the robot description read the same file through
:func:`load_config`, so they cannot disagree with the kinematics node.
"""
from dataclasses import dataclass
import pathlib

from acme_common.settings import ParameterSpec

from .geometry import DEFAULT_MODEL, KINEMATIC_MODELS, Geometry, JointLimits

__all__ = ['KinematicsConfig', 'MODEL_PARAMETER', 'MODEL_SPEC', 'load_config', 'parse_config']

#: Name of the ROS parameter that selects the kinematic model (``/**`` section of the file).
MODEL_PARAMETER = 'kinematic_model'
#: The parameter every node computing kinematics declares (kinematics, sequencer, state publisher).
MODEL_SPEC = ParameterSpec(MODEL_PARAMETER, DEFAULT_MODEL,
                           'The kinematic model of the graph (config/kinematics.yaml\'s /** section): '
                           'thesis_table_4_1 (Table 4-1 as published) or gimbal (thesis 3.3).',
                           choices=KINEMATIC_MODELS)


@dataclass(frozen=True)
class KinematicsConfig:
    """Joint limits and geometry (its ``model`` included) of one configuration, and where they came from."""

    limits: JointLimits
    geometry: Geometry
    source: str = 'defaults'


def _section(document, key, source):
    section = document.get(key, {}) if isinstance(document, dict) else None
    if not isinstance(section, dict):
        raise ValueError(f'{source}: {key}: a mapping expected, got {section!r}')
    parameters = section.get('ros__parameters', {})
    if not isinstance(parameters, dict):
        raise ValueError(f'{source}: {key}.ros__parameters: a mapping expected, got {parameters!r}')
    return parameters


def parse_config(document, source='kinematics.yaml'):
    """KinematicsConfig from a loaded params-file document; ValueError names the file and the field."""
    if not isinstance(document, dict):
        raise ValueError(f'{source}: a ROS params file (mapping of node names) expected')
    model = _section(document, '/**', source).get(MODEL_PARAMETER, DEFAULT_MODEL)
    node = _section(document, '/**/kinematics', source)
    try:
        limits = JointLimits.from_mapping(node.get('limits', {}))
    except (TypeError, ValueError) as error:
        raise ValueError(f'{source}: /**/kinematics limits: {error}') from error
    lengths = node.get('geometry', {})
    unknown = set(lengths) - set(Geometry.length_names())
    if unknown:
        raise ValueError(f'{source}: /**/kinematics geometry: unknown field(s) {sorted(unknown)}, '
                         f'expected some of {list(Geometry.length_names())}')
    try:
        geometry = Geometry(model=model, **{k: float(v) for k, v in lengths.items()})
    except (TypeError, ValueError) as error:
        field = f'/** {MODEL_PARAMETER}' if str(error).startswith('kinematic model') else '/**/kinematics geometry'
        raise ValueError(f'{source}: {field}: {error}') from error
    return KinematicsConfig(limits, geometry, source)


def load_config(path=None):
    """KinematicsConfig of a kinematics params file (default: ``kinematics.yaml`` found by
    ``acme_common.config_files.find_config``); FileNotFoundError or ValueError naming the file."""
    import yaml

    if path is None:
        from acme_common.config_files import find_config
        path = find_config('kinematics.yaml')
    path = pathlib.Path(path)
    try:
        document = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ValueError(f'{path}: not valid YAML: {error}') from error
    return parse_config(document, str(path))
