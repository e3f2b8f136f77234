"""Forward and inverse pose kinematics of ACME (modified DH + CoreXY), a pure library.

Metres and radians; q = (d1, LA, LB, theta4, theta5). Two kinematic models, chosen by
``Geometry.model`` (``config/kinematics.yaml``: ``kinematic_model``); see :mod:`acme_kinematics.geometry`.
"""
from .config import MODEL_PARAMETER, MODEL_SPEC, KinematicsConfig, load_config, parse_config
from .geometry import (DEFAULT_MODEL, HOME_Q, KINEMATIC_MODELS, LIMIT_NAMES, Geometry, JointLimits, motors_to_xy,
                       xy_to_motors)
from .kinematics import (Reach, UnreachablePoseError, fpk, fpk_closed_form, ipk, link_frames, ipk_closed_form,
                         reachability, tool_axis)
from .surface import normality_error, point_normal_reachability, pose_from_point_normal, tcp_transform

__all__ = ['HOME_Q', 'LIMIT_NAMES', 'KINEMATIC_MODELS', 'DEFAULT_MODEL', 'Geometry', 'JointLimits', 'motors_to_xy',
           'xy_to_motors', 'Reach', 'UnreachablePoseError', 'fpk', 'fpk_closed_form', 'link_frames', 'ipk',
           'ipk_closed_form', 'reachability', 'tool_axis', 'pose_from_point_normal', 'point_normal_reachability',
           'normality_error', 'tcp_transform', 'MODEL_PARAMETER', 'MODEL_SPEC', 'KinematicsConfig', 'load_config', 'parse_config']
