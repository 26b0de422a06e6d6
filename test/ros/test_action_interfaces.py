"""The action, service and message types added for execution and the plan action.

The action ``PlanPointToPoint`` promises the service's request as its goal
and the service's response as its result (fields, types, order, constants),
plus ``execution``; these tests hold the two to each other, so a field added
to one and not the other fails here. ``ExecutionResult``'s codes are distinct
and signed as documented; the installed definitions are the tree's.
"""

from __future__ import annotations

from pathlib import Path

from helpers.paths import ROOT

INTERFACES = ROOT / 'interfaces'


def _types():
    from base_reaction_planner_interfaces.action import PlanPointToPoint as Action
    from base_reaction_planner_interfaces.msg import ExecutionResult
    from base_reaction_planner_interfaces.srv import ExecuteLastPlan
    from base_reaction_planner_interfaces.srv import PlanPointToPoint as Service

    return Action, Service, ExecutionResult, ExecuteLastPlan


def _constants(message_type) -> dict:
    return {k: v for k, v in message_type.__class__.__prepare__('', ()).items() if k.isupper()}


def test_goal_is_the_service_request():
    action, service, _, _ = _types()
    assert list(action.Goal.get_fields_and_field_types().items()) == list(
        service.Request.get_fields_and_field_types().items())


def test_result_is_the_service_response_then_execution():
    action, service, _, _ = _types()
    result = list(action.Result.get_fields_and_field_types().items())
    response = list(service.Response.get_fields_and_field_types().items())
    assert result == response + [('execution', 'base_reaction_planner_interfaces/ExecutionResult')]
    assert _constants(action.Result) == _constants(service.Response)
    assert _constants(action.Result)  # the error codes are there at all


def test_feedback_fields():
    action, _, _, _ = _types()
    assert action.Feedback.get_fields_and_field_types() == {
        'method': 'string', 'stage': 'string', 'level': 'int32', 'intervals': 'int32', 'step': 'int32',
        'steps': 'int32', 'cost': 'double', 'elapsed': 'double'}


def test_execution_result_codes():
    _, _, execution, _ = _types()
    codes = _constants(execution)
    assert len(set(codes.values())) == len(codes), codes
    assert codes['NOT_REQUESTED'] == 0 and execution().code == execution.NOT_REQUESTED
    sent = {'SUCCEEDED', 'SENT', 'ACCEPTED'}
    assert all(codes[name] > 0 for name in sent)
    assert all(value < 0 for name, value in codes.items() if name not in sent | {'NOT_REQUESTED'})
    assert execution.get_fields_and_field_types() == {
        'code': 'int32', 'message': 'string', 'controller': 'string', 'interface': 'string',
        'controller_error_code': 'int32', 'controller_error_string': 'string'}


def test_execute_last_plan_service():
    _, _, _, execute = _types()
    assert execute.Request.get_fields_and_field_types() == {}
    assert execute.Response.get_fields_and_field_types() == {
        'success': 'boolean', 'message': 'string', 'execution': 'base_reaction_planner_interfaces/ExecutionResult'}


def test_installed_definitions_match_the_source():
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory('base_reaction_planner_interfaces'))
    for relative in ('action/PlanPointToPoint.action', 'msg/ExecutionResult.msg', 'srv/ExecuteLastPlan.srv'):
        assert (share / relative).read_text() == (INTERFACES / relative).read_text(), f'{relative}: rebuild: make venv'
