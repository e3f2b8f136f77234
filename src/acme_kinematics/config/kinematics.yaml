# Kinematics: the kinematic model, joint limits and the constant terms of the modified DH chain.
# Metres and radians. The defaults mirror acme_kinematics.JointLimits / Geometry (a test keeps
# them equal). The workspace is the thesis' recommended one; its centre is the home pose.
#
# kinematic_model is the one switch that every node computing kinematics follows (kinematics,
# bridge, sequencer; acme-cell starts them all with this file as well as their own):
#   thesis_table_4_1  Table 4-1 as published: tilt A turns about the tool axis, so the tool axis
#                     tilts in the x-z plane only (a fan of normals; single curvature)
#   gimbal            the gimbal of thesis 3.3: B and A both tilt the tool axis (a cone of normals;
#                     double curvature). See src/acme_kinematics/README.md.
/**:
  ros__parameters:
    kinematic_model: thesis_table_4_1
/**/kinematics:
  ros__parameters:
    limits:
      d1_min_m: 0.0
      d1_max_m: 0.076
      x_min_m: 0.0
      x_max_m: 0.267
      y_min_m: 0.0
      y_max_m: 0.212
      tilt_max_rad: 0.17453292519943295   # 10 deg
    geometry:
      d1_offset_m: 0.01795
      d2_offset_m: 0.17947
      d3_offset_m: 0.1239
      a1_m: 0.037
      a3_m: 0.0757
