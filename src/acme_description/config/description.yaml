# Robot description and state publisher (acme_description). SI units (m, rad).
# The kinematic chain and joint limits come from config/kinematics.yaml; this file says where ACME
# sits on the cobot and how its frames are named.
#   acme-description > acme.urdf            # the URDF with these settings
#   acme-state-publisher --ros-args -r __ns:=/acme --params-file config/description.yaml
/**:
  ros__parameters:
    # Prepended to every frame id, e.g. 'acme2_' for a second ACME in one TF tree: the URDF and /tf
    # (state_publisher), tcp_pose and clamp_wrench (bridge), avc/telemetry (avc) all read it.
    frame_prefix: ''
/**/state_publisher:
  ros__parameters:
    # Pose of ACME's base {0} in acme_mount, the frame bolted to the cobot's flange (tool0).
    # The thesis gives no flange geometry: measure it on the cell.
    mount_xyz_m: [0.0, 0.0, 0.0]
    mount_rpy_rad: [0.0, 0.0, 0.0]
    publish_rate_hz: 0.0    # 0: one /tf message per joint_states message
