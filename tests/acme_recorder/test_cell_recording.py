"""`acme-cell` end to end on a user's CAD hole list: the sim panel built from its points and normals, the
AVC engaged while each hole drills (the run report says so), and the job's one recording read back by
rosbags with every topic an integrator looks for, every frame id a link of the recorded URDF carrying
the configured frame prefix."""
import csv
import math
import os
import shutil
import subprocess
import sys
import uuid
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import pytest
from rosbags.highlevel import AnyReader

from acme_hw_bridge.sim.panel import load_point_normal_grid

ROOT = Path(__file__).resolve().parents[2]
PREFIX = 'cell9_'
pytestmark = pytest.mark.timeout(480)   # a bound for a busy machine; about a minute on a quiet one


@pytest.fixture(scope='module')
def cad_job(tmp_path_factory):
    """One acme-cell run: two holes of the barrel sample as a CAD list with its placement, frame prefix PREFIX."""
    work = tmp_path_factory.mktemp('cell')
    config = work / 'config'
    shutil.copytree(ROOT / 'config', config)
    description = config / 'description.yaml'
    description.write_text(description.read_text().replace("frame_prefix: ''", f"frame_prefix: '{PREFIX}'"))
    namespace = f'/acme_rec{uuid.uuid4().hex[:6]}'
    done = subprocess.run(
        [sys.executable, '-m', 'acme_sequencer.cell', '--namespace', namespace, '--speed', '10', '--holes', '2',
         '--poses', str(ROOT / 'samples' / 'barrel_panel.csv'), '--placement', str(ROOT / 'samples' / 'barrel_placement.yaml'),
         '--journal-dir', str(work / 'journal'), '--report-dir', str(work / 'runs'), '--log-dir', str(work / 'logs'),
         '--no-progress'], env=dict(os.environ, ACME_CONFIG_DIR=str(config)), capture_output=True, text=True,
        timeout=450)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return work, namespace


def _read(bag):
    """{topic: [decoded message]} through rosbags only."""
    out = {}
    with AnyReader([bag]) as reader:
        for connection, _, raw in reader.messages():
            out.setdefault(connection.topic, []).append(reader.deserialize(raw, connection.msgtype))
    return out


def test_the_cad_holes_are_drilled_on_a_panel_from_their_points_and_normals_with_the_avc_engaged(cad_job):
    work, _ = cad_job
    (report,) = (work / 'runs').glob('*-holes.csv')
    rows = list(csv.DictReader(report.open()))
    assert [row['outcome'] for row in rows] == ['DRILLED', 'DRILLED']
    for row in rows:
        # The sim's surface passes through each CAD point, tangent to its normal: the nose meets the panel
        # where the hole list says, square to it (on a flat sim panel the first hole, 1 mm below the crown and
        # leaning 2.6 deg, would be neither).
        assert abs(float(row['measured_z_mm']) - float(row['commanded_z_mm'])) < 0.5, row
        assert float(row['normality_error_deg']) < 0.2, row
        assert row['avc_state'] == 'engaged', row
        assert math.isfinite(float(row['vibration_rms_m_s2'])), row
    points, _ = load_point_normal_grid(work / 'logs' / 'cad_panel.csv')
    assert len(points) == 20               # the whole hole list makes the panel, not only the holes drilled


def test_the_job_leaves_one_recording_with_every_topic_and_frame(cad_job):
    work, ns = cad_job
    (bag,) = (work / 'runs' / 'recordings').iterdir()
    topics = _read(bag)
    expected = {f'{ns}/robot_description', '/rosout', f'{ns}/machine_state', f'{ns}/cell_handshake',
                f'{ns}/avc/telemetry', f'{ns}/clamp_force', f'{ns}/clamp_wrench', f'{ns}/tcp_pose', f'{ns}/joint_states',
                f'{ns}/tool_state', '/tf', '/tf_static', f'{ns}/drill_sequence/_action/status', f'{ns}/journal'}
    assert expected <= set(topics), expected - set(topics)
    assert any(m.engaged for m in topics[f'{ns}/avc/telemetry'])
    assert any(m.name.endswith('sequencer') for m in topics['/rosout'])
    links = {link.get('name') for link in ElementTree.fromstring(topics[f'{ns}/robot_description'][0].data).iter('link')}
    frames = {m.header.frame_id for topic in ('tcp_pose', 'clamp_wrench', 'avc/telemetry') for m in topics[f'{ns}/{topic}']}
    for tf in topics['/tf'] + topics['/tf_static']:
        frames |= {t.header.frame_id for t in tf.transforms} | {t.child_frame_id for t in tf.transforms}
    assert frames <= links, frames - links
    assert all(frame.startswith(PREFIX) for frame in frames)
    # The wrench is the clamp force, in the TCP frame, along its +z (the panel pushing the nose back).
    forces = {(m.header.stamp.sec, m.header.stamp.nanosec): m.force for m in topics[f'{ns}/clamp_force'] if not m.stale}
    wrenches = {(m.header.stamp.sec, m.header.stamp.nanosec): m.wrench for m in topics[f'{ns}/clamp_wrench']}
    common = forces.keys() & wrenches.keys()
    assert len(common) > 0.9 * len(forces)
    assert all(wrenches[k].force.z == forces[k] and wrenches[k].force.x == 0.0 for k in common)
    assert {m.header.frame_id for m in topics[f'{ns}/clamp_wrench']} == {f'{PREFIX}acme_tcp'}
