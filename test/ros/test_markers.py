"""The RViz markers of a plan on ``~/plan_markers`` (visualization_msgs/MarkerArray).

Over DDS, from a subscriber that joins after the plan (the topic is transient
local: RViz connecting later still gets the last plan). What is checked: every
marker is in the base frame; the namespaces hold the documented counts; the
tool path has a point per trajectory sample, starting at the start's tool
point and ending at the goal; the straight line joins the start's tool point
and the goal; the force and moment arrows sit at ``markers.arrow_count``
evenly spread samples (first and last included) and equal the response's
base_wrench there times the parameters' scales; the peak labels give the
response's peaks and the baseline's; a new plan replaces the markers
(DELETEALL first).
"""

from __future__ import annotations

import threading

import numpy as np
import pytest

from helpers.ros_rig import PARAMS_FILE, wait_for, wrench_arrays

NODE = 'base_reaction_planner'
FORCE_SCALE, MOMENT_SCALE, ARROWS = 0.05, 0.03, 7
OVERRIDES = {'wrench_publish_mode': 'burst', 'markers.force_scale': FORCE_SCALE,
             'markers.moment_scale': MOMENT_SCALE, 'markers.arrow_count': ARROWS}


@pytest.fixture(scope='module')
def params():
    from base_reaction_planner import parameters

    return dict(parameters.read_params_file(PARAMS_FILE), **OVERRIDES)


@pytest.fixture(scope='module')
def planner(rig):
    return rig.start_planner(dict(OVERRIDES))


def _late_subscriber(rig, planner):
    """A transient-local subscriber (as RViz's MarkerArray display can be set) joining now; its messages."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from visualization_msgs.msg import MarkerArray

    received = []
    lock = threading.Lock()

    def on_message(msg):
        with lock:
            received.append(msg)

    qos = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    subscription = rig.client_node.create_subscription(MarkerArray, planner.name(f'{NODE}/plan_markers'),
                                                       on_message, qos)

    def snapshot():
        with lock:
            return list(received)

    return subscription, snapshot


def _by_namespace(array):
    out = {}
    for marker in array.markers:
        out.setdefault(marker.ns, []).append(marker)
    return out


def _xyz(point):
    return np.array([point.x, point.y, point.z])


def test_markers_of_a_plan(rig, planner, params):
    from visualization_msgs.msg import Marker

    from base_reaction_planner import parameters
    from base_reaction_planner.core.model.kinematics import forward_kinematics

    response = planner.call(method='global', cost='force')
    assert response.success, response.message
    subscription, received = _late_subscriber(rig, planner)
    try:
        array = wait_for(lambda: received()[-1] if received() else None, what='the plan markers (transient local)')
    finally:
        rig.client_node.destroy_subscription(subscription)
    chain = parameters.build_chain(params)
    frame = chain.base_frame
    assert {m.header.frame_id for m in array.markers} == {frame}
    assert array.markers[0].action == Marker.DELETEALL
    groups = _by_namespace(array)
    samples = len(response.trajectory.points)
    counts = {ns: len(ms) for ns, ms in groups.items()}
    assert counts == {'': 1, 'tool_path': 1, 'straight_line': 1, 'base_frame': 4, 'base_force': ARROWS,
                      'base_moment': ARROWS, 'peaks': 4}
    for ns, ms in groups.items():
        assert len({m.id for m in ms}) == len(ms), f'ids repeat in {ns}'

    # the tool path: one point per sample, from the start's tool point to the goal
    path = np.array([_xyz(p) for p in groups['tool_path'][0].points])
    assert groups['tool_path'][0].type == Marker.LINE_STRIP and len(path) == samples
    start_tool = forward_kinematics(chain, np.array(response.trajectory.points[0].positions))
    np.testing.assert_allclose(path[0], start_tool, atol=1e-9)
    np.testing.assert_allclose(path[-1], params['goal'], atol=1e-8)
    line = np.array([_xyz(p) for p in groups['straight_line'][0].points])
    np.testing.assert_allclose(line, [path[0], params['goal']], atol=1e-8)

    # arrows: ARROWS samples spread evenly, first and last; force and moment times the scales
    _, force, moment = wrench_arrays(response.base_wrench)
    expected = np.round(np.linspace(0, samples - 1, ARROWS)).astype(int)
    assert expected[0] == 0 and expected[-1] == samples - 1
    for ns, wrench, scale in (('base_force', force, FORCE_SCALE), ('base_moment', moment, MOMENT_SCALE)):
        arrows = sorted(groups[ns], key=lambda m: m.id)
        assert all(m.type == Marker.ARROW and len(m.points) == 2 for m in arrows)
        tails = np.array([_xyz(m.points[0]) for m in arrows])
        heads = np.array([_xyz(m.points[1]) for m in arrows])
        np.testing.assert_allclose(tails, path[expected], atol=1e-12)
        np.testing.assert_allclose(heads - tails, scale * wrench[expected], rtol=1e-9, atol=1e-12)
    colours = {ns: {(round(m.color.r * 255), round(m.color.g * 255), round(m.color.b * 255)) for m in groups[ns]}
               for ns in ('base_force', 'base_moment')}
    assert colours == {'base_force': {(204, 51, 51)}, 'base_moment': {(204, 204, 51)}}  # RViz's Wrench display

    # peaks: the arrow at the sample of the largest |F0| / |N0|, labelled with it and the baseline's
    peaks = sorted(groups['peaks'], key=lambda m: m.id)
    for arrow, label, wrench, scale, peak, baseline, unit in (
            (peaks[0], peaks[1], force, FORCE_SCALE, response.peak_force, response.baseline_peak_force, 'N'),
            (peaks[2], peaks[3], moment, MOMENT_SCALE, response.peak_moment, response.baseline_peak_moment, 'N m')):
        index = int(np.argmax(np.linalg.norm(wrench, axis=1)))
        assert np.linalg.norm(wrench[index]) == pytest.approx(peak, rel=1e-12)
        np.testing.assert_allclose(_xyz(arrow.points[1]) - _xyz(arrow.points[0]), scale * wrench[index], atol=1e-12)
        assert label.type == Marker.TEXT_VIEW_FACING
        assert f'{peak:.4g} {unit} at t = ' in label.text, label.text
        assert f'baseline (fixed): {baseline:.4g} {unit}' in label.text, label.text
    assert groups['base_frame'][3].text == frame


def test_a_new_plan_replaces_the_markers(rig, planner):
    from visualization_msgs.msg import Marker

    subscription, received = _late_subscriber(rig, planner)
    try:
        planner.call(method='fixed', cost='moment', goal=[1.25, -0.45, 0.25])
        second = planner.call(method='fixed', cost='moment', goal=[1.3, -0.4, 0.3])
        assert second.success
        n = len(second.trajectory.points)

        def latest():
            got = received()
            return got[-1] if got and len(_by_namespace(got[-1])['tool_path'][0].points) == n and np.allclose(
                _xyz(_by_namespace(got[-1])['tool_path'][0].points[-1]), [1.3, -0.4, 0.3], atol=1e-8) else None

        array = wait_for(latest, what='the second plan\'s markers')
        assert array.markers[0].action == Marker.DELETEALL
    finally:
        rig.client_node.destroy_subscription(subscription)


def test_arrow_samples_spread_evenly_without_repeats():
    from base_reaction_planner.ros.markers import arrow_samples

    assert arrow_samples(5, 20).tolist() == [0, 1, 2, 3, 4]  # fewer samples than arrows: each once
    picked = arrow_samples(201, 20)
    assert len(picked) == 20 and picked[0] == 0 and picked[-1] == 200
    gaps = np.diff(picked)
    assert gaps.max() - gaps.min() <= 1  # regular intervals, to the sample


def test_the_rviz_config_shows_the_markers_the_wrench_and_the_robot():
    """config/planner.rviz is YAML whose displays subscribe to the node's topics (as a root-namespace node names
    them), with the markers' QoS and colours; RViz itself is not installable here."""
    import yaml

    from base_reaction_planner.ros import markers
    from base_reaction_planner.ros.node import MARKERS_TOPIC, WRENCH_TOPIC
    from helpers.paths import ROOT

    config = yaml.safe_load((ROOT / 'config' / 'planner.rviz').read_text())
    displays = {d['Class']: d for d in config['Visualization Manager']['Displays']}
    assert set(displays) >= {'rviz_default_plugins/MarkerArray', 'rviz_default_plugins/Wrench',
                             'rviz_default_plugins/RobotModel', 'rviz_default_plugins/Grid'}
    marker_display = displays['rviz_default_plugins/MarkerArray']
    assert marker_display['Topic']['Value'] == f"/{NODE}/{MARKERS_TOPIC.removeprefix('~/')}"
    assert marker_display['Topic']['Durability Policy'] == 'Transient Local'  # the last plan on connecting
    assert set(marker_display['Namespaces']) == {markers.TOOL_PATH, markers.STRAIGHT_LINE, markers.BASE_FRAME,
                                                 markers.BASE_FORCE, markers.BASE_MOMENT, markers.PEAKS}
    wrench = displays['rviz_default_plugins/Wrench']
    assert wrench['Topic']['Value'] == f'/{WRENCH_TOPIC}'
    rgb = [round(255 * c) for c in markers.FORCE_COLOR], [round(255 * c) for c in markers.MOMENT_COLOR]
    assert [int(v) for v in wrench['Force Color'].split(';')] == rgb[0]
    assert [int(v) for v in wrench['Torque Color'].split(';')] == rgb[1]
    assert displays['rviz_default_plugins/RobotModel']['Description Topic']['Value'] == '/robot_description'
    assert config['Visualization Manager']['Global Options']['Fixed Frame'] == 'base_link'
