"""RViz markers of a plan (``~/plan_markers``, visualization_msgs/MarkerArray): path, base frame, base wrench.

One MarkerArray per successful plan, every marker in the plan's base frame
(header.stamp zero: RViz uses the latest transform), lifetime forever:

==================  =====================================================================================
namespace           what
==================  =====================================================================================
(first, DELETEALL)  clears the previous plan's markers
``tool_path``       LINE_STRIP through the planned tool point g(q) at every trajectory sample
``straight_line``   LINE_STRIP from the line's start to its end, r(0) → r(T): the commanded straight line
``base_frame``      ARROWs along the base frame's x, y, z (red, green, blue, :data:`AXIS_LENGTH`), and its name
``base_force``      one ARROW per chosen sample, from the tool point to tool point + ``force_scale`` · F₀
``base_moment``     the same with ``moment_scale`` · N₀
``peaks``           ARROWs of F₀ and N₀ at the samples of peak \\|F₀\\| and peak \\|N₀\\| and a TEXT_VIEW_FACING
                    label beside each: the peak, its time, and the baseline's (``fixed``) peak
==================  =====================================================================================

The chosen samples are ``markers.arrow_count`` indices spread evenly over the
trajectory's samples, the first and last included (fewer if the plan has
fewer samples). Force and moment colours are those of RViz's Wrench display
(force 204, 51, 51; torque 204, 204, 51). The arrows show the wrench the arm
exerts on the base (held fixed), drawn where the tool is at that instant: they
say *when* along the motion the base is pushed how hard, not where.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Point, Vector3
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker, MarkerArray

from base_reaction_planner.core.plan import Plan, PlanSummary

FORCE_COLOR = (204 / 255, 51 / 255, 51 / 255)
"""RViz Wrench display's default force colour."""
MOMENT_COLOR = (204 / 255, 204 / 255, 51 / 255)
"""RViz Wrench display's default torque colour."""
PATH_COLOR = (0.2, 0.7, 1.0)
LINE_COLOR = (0.7, 0.7, 0.7)
AXIS_LENGTH = 0.25  # m
PATH_WIDTH = 0.01  # m
LINE_WIDTH = 0.005  # m
SHAFT_DIAMETER = 0.01  # m, arrows
HEAD_DIAMETER = 0.025  # m
HEAD_LENGTH = 0.03  # m
TEXT_HEIGHT = 0.06  # m
LABEL_OFFSET = np.array([0.0, 0.0, 0.1])  # m, a label above its point

TOOL_PATH, STRAIGHT_LINE, BASE_FRAME, BASE_FORCE, BASE_MOMENT, PEAKS = (
    'tool_path', 'straight_line', 'base_frame', 'base_force', 'base_moment', 'peaks')


@dataclass(frozen=True)
class MarkerSettings:
    """The ``markers.*`` parameters."""

    force_scale: float = 0.02  # m/N
    moment_scale: float = 0.02  # m/(N m)
    arrow_count: int = 20

    @classmethod
    def from_params(cls, params: dict) -> 'MarkerSettings':
        return cls(float(params['markers.force_scale']), float(params['markers.moment_scale']),
                   int(params['markers.arrow_count']))


def arrow_samples(samples: int, count: int) -> np.ndarray:
    """Indices of ``count`` samples of ``samples`` spread evenly, first and last included, without repeats."""
    return np.unique(np.round(np.linspace(0, samples - 1, min(count, samples))).astype(int))


def _point(v) -> Point:
    return Point(x=float(v[0]), y=float(v[1]), z=float(v[2]))


def _color(rgb, alpha: float = 1.0) -> ColorRGBA:
    return ColorRGBA(r=float(rgb[0]), g=float(rgb[1]), b=float(rgb[2]), a=float(alpha))


def _marker(frame: str, ns: str, marker_id: int, kind: int, rgb) -> Marker:
    marker = Marker(ns=ns, id=marker_id, type=kind, action=Marker.ADD, lifetime=Duration(), frame_locked=False)
    marker.header.frame_id = frame
    marker.pose.orientation.w = 1.0
    marker.color = _color(rgb)
    return marker


def _arrow(frame: str, ns: str, marker_id: int, tail, head, rgb) -> Marker:
    marker = _marker(frame, ns, marker_id, Marker.ARROW, rgb)
    marker.points = [_point(tail), _point(head)]
    marker.scale = Vector3(x=SHAFT_DIAMETER, y=HEAD_DIAMETER, z=HEAD_LENGTH)
    return marker


def _text(frame: str, ns: str, marker_id: int, where, text: str, rgb) -> Marker:
    marker = _marker(frame, ns, marker_id, Marker.TEXT_VIEW_FACING, rgb)
    marker.pose.position = _point(where)
    marker.scale.z = TEXT_HEIGHT
    marker.text = text
    return marker


def _line(frame: str, ns: str, points, width: float, rgb) -> Marker:
    marker = _marker(frame, ns, 0, Marker.LINE_STRIP, rgb)
    marker.points = [_point(p) for p in points]
    marker.scale.x = width
    return marker


def _peak_label(name: str, unit: str, value: float, time: float, baseline: float | None) -> str:
    text = f'peak |{name}| {value:.4g} {unit} at t = {time:.3g} s'
    if baseline is not None and np.isfinite(baseline):
        text += f'\nbaseline (fixed): {baseline:.4g} {unit}'
    return text


def plan_markers(plan: Plan, baseline: PlanSummary | None, settings: MarkerSettings = MarkerSettings()) -> MarkerArray:
    """The MarkerArray of ``plan`` (module doc); ``baseline`` the fixed baseline's figures, or None if it failed."""
    frame = plan.base_frame
    tool = np.asarray(plan.ee_position, dtype=float)
    force = np.asarray(plan.base_force, dtype=float)
    moment = np.asarray(plan.base_moment, dtype=float)
    clear = Marker(action=Marker.DELETEALL)
    clear.header.frame_id = frame
    markers = [
        clear,
        _line(frame, TOOL_PATH, tool, PATH_WIDTH, PATH_COLOR),
        _line(frame, STRAIGHT_LINE, [plan.ee_target[0], plan.ee_target[-1]], LINE_WIDTH, LINE_COLOR),
    ]
    for axis, rgb in enumerate(((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))):
        markers.append(_arrow(frame, BASE_FRAME, axis, np.zeros(3), AXIS_LENGTH * np.eye(3)[axis], rgb))
    markers.append(_text(frame, BASE_FRAME, 3, -LABEL_OFFSET, frame, (1.0, 1.0, 1.0)))
    for k, index in enumerate(arrow_samples(len(plan.time), settings.arrow_count)):
        markers.append(_arrow(frame, BASE_FORCE, k, tool[index], tool[index] + settings.force_scale * force[index],
                              FORCE_COLOR))
        markers.append(_arrow(frame, BASE_MOMENT, k, tool[index],
                              tool[index] + settings.moment_scale * moment[index], MOMENT_COLOR))
    for k, (name, unit, values, scale, rgb, base_peak) in enumerate((
            ('F0', 'N', force, settings.force_scale, FORCE_COLOR, None if baseline is None else baseline.peak_force),
            ('N0', 'N m', moment, settings.moment_scale, MOMENT_COLOR,
             None if baseline is None else baseline.peak_moment))):
        index = int(np.argmax(np.linalg.norm(values, axis=1)))
        peak = float(np.linalg.norm(values[index]))
        head = tool[index] + scale * values[index]
        markers.append(_arrow(frame, PEAKS, 2 * k, tool[index], head, rgb))
        label = _peak_label(name, unit, peak, float(plan.time[index]), base_peak)
        markers.append(_text(frame, PEAKS, 2 * k + 1, head + (k + 1) * LABEL_OFFSET, label, rgb))
    return MarkerArray(markers=markers)
