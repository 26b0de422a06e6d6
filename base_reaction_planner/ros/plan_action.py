"""The ``plan_point_to_point`` action: the planning service as an action, with feedback and cancel.

Goal = the service's request, result = the service's response plus
``execution`` (base_reaction_planner_interfaces/action/PlanPointToPoint). A
goal is planned exactly as a service request is (the node's
``handle_request``: same defaults, checks, queue, base_wrench playback,
markers and, with ``execute``, execution), while:

* **feedback** is published from the core's progress reports
  (:mod:`base_reaction_planner.core.progress`): method, stage, refinement level
  and its intervals, SQP iteration or step, the current cost and the seconds
  since the goal started; at each new level or step at once, otherwise at most
  every :data:`FEEDBACK_PERIOD`;
* **cancel** is honoured at the core's next cancellation check (within one
  refinement level, SQP iteration or step): the goal ends CANCELED with
  ``error_code`` CANCELLED. A goal cut short by the node shutting down ends
  ABORTED with CANCELLED; a failed plan ABORTED with its code; a plan SUCCEEDED.
"""

from __future__ import annotations

import math
import threading
import time

from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup

from base_reaction_planner.core import cancellation
from base_reaction_planner_interfaces.action import PlanPointToPoint as PlanAction
from base_reaction_planner_interfaces.srv import PlanPointToPoint

ACTION_NAME = 'plan_point_to_point'
FEEDBACK_PERIOD = 0.1
"""Least time between two feedback messages of one goal [s], unless the level or step changes."""
CANCELLED_BY_CLIENT = 'the goal was cancelled by its client'


def copy_fields(source, target):
    """Set each field of ``target`` that ``source`` also has to ``source``'s value; ``target``."""
    for name in target.get_fields_and_field_types():
        if hasattr(source, name):
            setattr(target, name, getattr(source, name))
    return target


class FeedbackPublisher:
    """A progress listener (``core.progress``) that publishes a goal's feedback and notices its cancel request."""

    def __init__(self, goal_handle, token: cancellation.CancellationToken, method: str = ''):
        self._goal = goal_handle
        self._token = token
        self._started = time.monotonic()
        self._last_sent = -math.inf
        self._lock = threading.Lock()
        self.feedback = PlanAction.Feedback(method=method, cost=math.nan)
        self.sent = 0

    def __call__(self, fields: dict) -> None:
        if self._goal.is_cancel_requested:
            self._token.cancel(CANCELLED_BY_CLIENT)  # raised at the core's next check
        with self._lock:
            feedback = self.feedback
            new = (fields.get('stage') == 'refinement level' and fields.get('level') != feedback.level) or (
                fields.get('stage') == 'step' and fields.get('step') != feedback.step)
            self._update(feedback, fields)
            now = time.monotonic()
            if new or now - self._last_sent >= FEEDBACK_PERIOD:
                self.send(now)

    @staticmethod
    def _update(feedback, fields: dict) -> None:
        stage = fields.get('stage', feedback.stage)
        if 'method' in fields:
            feedback.method = str(fields['method'])
        if stage == 'refinement level':
            feedback.level = int(fields.get('level', 0))
            feedback.intervals = int(fields.get('intervals', 0))
            feedback.step = feedback.steps = 0
        elif stage == 'sqp iteration':
            feedback.step = int(fields.get('iteration', 0))
            feedback.steps = 0
        elif stage == 'step':
            feedback.step = int(fields.get('step', 0))
            feedback.steps = int(fields.get('steps', 0))
        elif stage == 'baseline':
            feedback.level = feedback.intervals = feedback.step = feedback.steps = 0
            feedback.cost = math.nan
        if 'cost' in fields and stage != 'baseline':
            cost = float(fields['cost'])
            if math.isfinite(cost) or stage == 'refinement level':
                feedback.cost = cost
        feedback.stage = str(stage)

    def send(self, now: float | None = None) -> None:
        now = time.monotonic() if now is None else now
        self.feedback.elapsed = now - self._started
        self._goal.publish_feedback(self.feedback)
        self._last_sent = now
        self.sent += 1


class PlanActionServer:
    """The action server of a planner node; ``handle_request(request, response, token, listener)`` plans a goal
    and returns ``(response, execution)`` (the node's request handler, shared with the service)."""

    def __init__(self, node, handle_request, default_method):
        self._node = node
        self._handle_request = handle_request
        self._default_method = default_method
        self._tokens: dict[bytes, cancellation.CancellationToken] = {}
        self._lock = threading.Lock()
        self.server = ActionServer(
            node, PlanAction, ACTION_NAME, execute_callback=self._execute, goal_callback=self._on_goal,
            cancel_callback=self._on_cancel, callback_group=ReentrantCallbackGroup())

    def _token(self, goal_handle) -> cancellation.CancellationToken:
        with self._lock:
            return self._tokens.setdefault(bytes(goal_handle.goal_id.uuid), cancellation.CancellationToken())

    @staticmethod
    def _on_goal(_goal) -> GoalResponse:
        return GoalResponse.ACCEPT  # checked when planned, like a service request

    def _on_cancel(self, goal_handle) -> CancelResponse:
        self._token(goal_handle).cancel(CANCELLED_BY_CLIENT)
        return CancelResponse.ACCEPT

    def _execute(self, goal_handle):
        token = self._token(goal_handle)
        try:
            if goal_handle.is_cancel_requested:
                token.cancel(CANCELLED_BY_CLIENT)
            request = copy_fields(goal_handle.request, PlanPointToPoint.Request())
            listener = FeedbackPublisher(goal_handle, token, request.method or self._default_method())
            response, execution = self._handle_request(request, PlanPointToPoint.Response(), token, listener)
            result = copy_fields(response, PlanAction.Result())
            result.execution = execution
            if response.success:  # planned (a cancel that came too late changes nothing)
                goal_handle.succeed()
            elif goal_handle.is_cancel_requested:
                goal_handle.canceled()
            else:
                goal_handle.abort()
            return result
        finally:
            with self._lock:
                self._tokens.pop(bytes(goal_handle.goal_id.uuid), None)

    def destroy(self) -> None:
        self.server.destroy()
