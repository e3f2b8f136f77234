"""Helper processes of the two-host test, each run inside a network namespace with `ip netns exec`.

    host_agent.py watch NS          # on "pi": print the machine's drill and Z state as JSON lines
    host_agent.py drive NS JOB      # on "cell": drill JOB, print events as JSON lines; on stdin
                                    # "resume", resume the job and print its result

Every line on stdout is one JSON object, flushed at once.
"""
import json
import sys
import threading
import time
from pathlib import Path


def emit(**fields):
    print(json.dumps({'t': time.monotonic(), **fields}), flush=True)


def watch(namespace):
    import rclpy
    from rclpy.node import Node
    from rclpy.qos import qos_profile_sensor_data
    from sensor_msgs.msg import JointState

    from acme_msgs.msg import ToolState

    rclpy.init()
    node = Node('pi_watch', namespace=namespace)
    state = {'drill_on': None, 'fault': None, 'd1': None}

    def on_tool(msg):
        if (msg.drill_on, msg.fault) != (state['drill_on'], state['fault']):
            state['drill_on'], state['fault'] = msg.drill_on, msg.fault
            emit(kind='tool', drill_on=msg.drill_on, fault=msg.fault, d1=state['d1'])

    def on_motors(msg):
        d1 = round(msg.position[0], 4)
        retracted = d1 >= 0.074
        if state['d1'] is None or retracted != (state['d1'] >= 0.074):
            emit(kind='z', d1=d1, retracted=retracted)
        state['d1'] = d1
    node.create_subscription(ToolState, 'tool_state', on_tool, 50)
    node.create_subscription(JointState, 'motor_states', on_motors, qos_profile_sensor_data)
    emit(kind='ready')
    rclpy.spin(node)


def drive(namespace, job_id):
    import rclpy

    from acme_sequencer.commander import AcmeCommander
    from acme_sequencer.poses import load_poses

    holes = load_poses(Path(__file__).resolve().parents[2] / 'samples' / 'grid_5x10.txt')[12:14]
    rclpy.init()
    acme = AcmeCommander(namespace, node_name='cell_drive', lost_after_s=60.0)
    emit(kind='active', ok=acme.wait_until_active(60.0))
    midhole = threading.Event()

    def on_feedback(feedback):
        if feedback.phase == 'drilling' and not midhole.is_set():          # the first hole, mid-hole
            midhole.set()
            emit(kind='midhole', hole=feedback.hole_id)

    def result(name):
        job = acme.get_job_result()
        emit(kind=name, result=acme.get_result().name, message=job.message if job else '',
             holes={h.id: h.outcome for h in job.holes} if job else {},
             handshake=acme.get_handshake().detail if acme.get_handshake() else '')

    # 20 s of drilling (2 s wall at x10): the link goes down while the drill is on, whatever the host's load;
    # 5 s (0.5 s wall) could end before the bridge missed its first heartbeats.
    emit(kind='sent', ok=acme.drill_holes(holes, job_id, placement_confirmed=True, drill_time_s=20.0,
                                          feedback_callback=on_feedback))
    acme.wait_until_complete(120.0)
    result('first')
    for line in sys.stdin:
        if line.strip() == 'resume':
            emit(kind='sent', ok=acme.drill_holes(holes, job_id, placement_confirmed=True, drill_time_s=1.0,
                                                  resume=True))
            acme.wait_until_complete(120.0)
            result('resumed')
            break
    acme.destroy()
    rclpy.try_shutdown()


if __name__ == '__main__':
    if sys.argv[1] == 'watch':
        watch(sys.argv[2])
    else:
        drive(sys.argv[2], sys.argv[3])
