# diagnostic_aggregator's analyzers for ACME (ROS params-file format; the aggregator node is "analyzers"):
#   ros2 run diagnostic_aggregator aggregator_node --ros-args --params-file config/diagnostics_analyzers.yaml
# /diagnostics_agg (rqt_robot_monitor) then shows /Cell/acme/Bridge/<servos, z_actuators, load_cell, vacuum, tool,
# node, backend <device>> and /Cell/acme/Vibration control/vibration control.
# Every status name carries its node's namespace ("/acme/bridge: servos", "/acme/avc: vibration control"), so a
# second ACME never overwrites these rows: for one in /acme2, copy the "acme" group under a key "acme2" with /acme2
# in its prefixes and names. tests/workspace/test_diagnostics_analyzers.py checks them against what the nodes publish.
/**/analyzers:
  ros__parameters:
    path: Cell
    acme:
      type: diagnostic_aggregator/AnalyzerGroup
      path: acme
      analyzers:
        bridge:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Bridge
          find_and_remove_prefix: ['/acme/bridge: ']
          # Missing ones show as errors: the bridge always publishes these (the backend's devices vary).
          expected: ['/acme/bridge: servos', '/acme/bridge: z_actuators', '/acme/bridge: load_cell',
                     '/acme/bridge: vacuum', '/acme/bridge: tool', '/acme/bridge: node']
        avc:
          type: diagnostic_aggregator/GenericAnalyzer
          path: Vibration control
          find_and_remove_prefix: ['/acme/avc: ']
