"""ACME next to a Universal Robots cobot: a mock of ur_robot_driver's interfaces and the two-panel cell example."""
