"""Joint names of ACME, in the thesis' joint order q = (d1, LA, LB, theta4, theta5).

d1 is the Z stroke (m), LA and LB the CoreXY motor belt travels (m), theta4 the tilt B (pitch, rad)
and theta5 the tilt A (roll, rad). Every node publishes and reads joint states with these names.
"""

JOINT_NAMES = ('acme_z', 'acme_corexy_a', 'acme_corexy_b', 'acme_tilt_b', 'acme_tilt_a')
Z, COREXY_A, COREXY_B, TILT_B, TILT_A = range(5)
JOINT_COUNT = len(JOINT_NAMES)
