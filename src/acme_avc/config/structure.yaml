# Structural model of ACME (acme_avc.structure.StructureParams): thesis Tables 4-2 and 4-3.
# SI units (kg, m, kg m^2, N/m, N s/m, N m/rad). Mirrors the dataclass defaults; a test keeps the two equal.
# Read by `acme-structure --config` and by nodes that build the plant. Unknown keys are refused.
structure:
  ros__parameters:
    # Table 4-2: mass, centre of mass in the body's link frame, principal inertia about the CoM.
    frame:
      mass_kg: 10.398
      com_m: [0.2947, 0.2882, 0.0856]
      principal_inertia_kg_m2: [0.7296, 0.8512, 1.4088]
    y_carriage:
      mass_kg: 2.154
      com_m: [0.0008, 0.2574, 0.0]
      principal_inertia_kg_m2: [0.0829, 0.0077, 0.0756]
    x_carriage:
      mass_kg: 1.432
      com_m: [-0.0418, -0.0077, -0.0032]
      principal_inertia_kg_m2: [0.0122, 0.0044, 0.0130]
    b_rotation:
      mass_kg: 1.046
      com_m: [-0.1455, 0.0, 0.0]
      principal_inertia_kg_m2: [0.0062, 0.0036, 0.0037]
    a_rotation:          # includes the drilling unit (ADU)
      mass_kg: 4.196
      com_m: [-0.2445, -0.0039, 0.0]
      principal_inertia_kg_m2: [0.0032, 0.0511, 0.0513]
    # Table 4-3, per suction cup (four cups) and for the clamped carriage axes.
    cup_planar_stiffness_n_m: 2.25e5
    cup_planar_damping_n_s_m: 15.0
    cup_torsion_stiffness_n_m_rad: 2.5e6
    cup_torsion_damping_n_m_s_rad: 15.0
    cup_normal_stiffness_n_m: 3.37e6
    cup_normal_damping_n_s_m: 15.0
    x_joint_stiffness_n_m: 4.51e5
    x_joint_damping_n_s_m: 15.0
    y_joint_stiffness_n_m: 1.73e5
    y_joint_damping_n_s_m: 15.0
    # Not in the thesis (see acme_avc.structure.params): cups under the four Z actuators, flat
    # [x1, y1, x2, y2, ...] in {0}; the cups' plane where the nose is at full Z stroke.
    cup_positions_xy_m: [0.0237, 0.0392, 0.5657, 0.0392, 0.5657, 0.5372, 0.0237, 0.5372]
    cup_plane_z_m: -0.05775
