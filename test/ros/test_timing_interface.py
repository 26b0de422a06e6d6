"""Optimised speed laws at the interfaces: request fields, parameters, the service over DDS, the command line.

* ``timing``, ``max_base_force``, ``max_base_moment`` in a request override the
  parameters (empty / zero: the parameter), bad values are INVALID_REQUEST,
  unsupported (method, timing) pairs too, and so are parameter sets with one;
* ``ros2 service call``-equivalent requests with ``timing: optimal``,
  ``min_peak`` and ``time_optimal, max_base_force: 10.0`` answer what the core
  plans, the response's ``duration`` is the plan's, the ``baseline_*``
  figures are the cycloid ``fixed`` plan of that duration;
* a cycloid plan above a limit is refused (INFEASIBLE_TIMING) with the shortest duration;
* the command line plans every timing, names the files by timing and draws the timing figure.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from base_reaction_planner import parameters
from base_reaction_planner.cli import main as cli
from base_reaction_planner.core import errors, planner
from base_reaction_planner.core.planner import PlanResult
from base_reaction_planner.core.problem import PlanningProblem
from base_reaction_planner.core.timing.timed_plan import cycloid_problem
from base_reaction_planner.ros import conversions as conv
from helpers.ros_rig import (
    PARAMS_FILE,
    assert_response_matches_plan,
    configured,
    make_request,
)

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope='module')
def params():
    values = parameters.read_params_file(PARAMS_FILE)
    values['wrench_publish_mode'] = 'burst'
    return values


def core_problem(params, **settings) -> PlanningProblem:
    return PlanningProblem(
        parameters.build_chain(params), np.array(params['start_positions']), np.array(params['goal']),
        params['duration'], params['max_acceleration'], tuple(params['robot.redundant_joints']),
        dataclasses.replace(parameters.build_settings(params), **settings))


# ------------------------------------------------------------------ requests and parameters


def test_timing_fields_default_to_the_parameters_and_override_them(params):
    resolved = conv.resolve_request(make_request(), configured(params))
    s = resolved.problem.settings
    assert (s.timing, s.max_base_force, s.max_base_moment) == ('cycloid', 0.0, 0.0)
    request = make_request(method='fixed', timing='time_optimal', max_base_force=10.0, max_base_moment=7.5)
    s = conv.resolve_request(request, configured(params)).problem.settings
    assert (s.timing, s.max_base_force, s.max_base_moment) == ('time_optimal', 10.0, 7.5)
    limited = dict(params, timing='min_peak', method='fixed', max_base_force=12.0)
    s = conv.resolve_request(make_request(), configured(limited)).problem.settings
    assert (s.timing, s.max_base_force) == ('min_peak', 12.0)


@pytest.mark.parametrize('fields, pattern', [
    (dict(timing='fastest'), "unknown timing 'fastest'; known timings: cycloid, optimal, min_peak, time_optimal"),
    (dict(max_base_force=-1.0), r'max_base_force must be > 0 N \(0 means the parameter'),
    (dict(max_base_moment=math.nan), 'max_base_moment must be finite'),
    (dict(method='local', timing='optimal'), "timing 'optimal' plans with method 'fixed' or 'global', not 'local'"),
    (dict(method='global', timing='time_optimal'), "timing 'time_optimal' plans with method 'fixed', not 'global'"),
])
def test_bad_timing_fields_are_invalid_requests(params, fields, pattern):
    with pytest.raises(errors.InvalidRequest, match=pattern):
        conv.resolve_request(make_request(**fields), configured(params))


def test_a_parameter_set_with_an_unsupported_method_and_timing_is_refused(params):
    configured(dict(params, method='fixed', timing='min_peak'))
    configured(dict(params, method='global', timing='optimal'))
    with pytest.raises(parameters.ConfigError, match="parameters 'method' and 'timing'"):
        configured(dict(params, method='global', timing='min_peak'))
    with pytest.raises(parameters.ConfigError, match="must be one of cycloid, optimal, min_peak, time_optimal"):
        parameters.check_value('timing', 'fast')
    with pytest.raises(parameters.ConfigError, match="must be >= 0"):
        parameters.check_value('max_base_force', -2.0)


def test_response_duration_and_message_say_the_timing(srv, params):
    problem = core_problem(params, timing='time_optimal', max_base_force=10.0)
    plan = planner.plan(problem, 'fixed', 'force')
    baseline = planner.plan(cycloid_problem(problem, plan.time[-1]), 'fixed', 'force')
    resolved = conv.ResolvedRequest(problem, 'fixed', 'force', 'parameter')
    response = conv.fill_response(srv.Response(), resolved, PlanResult(plan, baseline, '', 0.1))
    assert response.duration == plan.time[-1] == pytest.approx(1.9004, abs=1e-4)
    assert f'timing time_optimal: duration {plan.time[-1]:.6g} s' in response.message
    assert response.baseline_peak_force > 10.0 >= response.peak_force / 1.001


# ------------------------------------------------------------------ the service


@pytest.fixture(scope='module')
def node(rig):
    return rig.start_planner({'wrench_publish_mode': 'burst'})


@pytest.mark.parametrize('fields, settings', [
    (dict(timing='optimal'), dict(timing='optimal')),
    (dict(timing='min_peak'), dict(timing='min_peak')),
    (dict(timing='time_optimal', max_base_force=10.0), dict(timing='time_optimal', max_base_force=10.0)),
], ids=['optimal', 'min_peak', 'time_optimal'])
def test_service_calls_with_a_timing_answer_the_cores_plan(node, params, fields, settings):
    response = node.call(method='fixed', cost='force', **fields)
    assert response.success and response.executable, response.message
    problem = core_problem(params, **settings)
    plan = planner.plan(problem, 'fixed', 'force')
    baseline = planner.plan(cycloid_problem(problem, plan.time[-1]), 'fixed', 'force')
    assert_response_matches_plan(response, plan, baseline, tol=1e-9)
    assert response.duration == pytest.approx(plan.time[-1], abs=1e-12)
    assert f"timing {settings['timing']}" in response.message
    if settings['timing'] == 'optimal':
        assert response.cost_integral < 0.86 * response.baseline_cost_integral
    elif settings['timing'] == 'min_peak':
        assert response.peak_force <= 8.96 < response.baseline_peak_force
    else:
        assert response.duration < params['duration'] and response.peak_force <= 10.0 * 1.001


def test_service_refuses_a_cycloid_above_the_limit_with_the_shortest_duration(node, srv):
    response = node.call(method='fixed', cost='force', max_base_force=10.0)
    assert not response.success and response.error_code == srv.Response.INFEASIBLE_TIMING, response.message
    assert 'max_base_force 10 N' in response.message and '1.9004' in response.message


def test_service_refuses_an_unsupported_pair_as_a_bad_request(node, srv):
    response = node.call(method='pinv', timing='optimal')
    assert response.error_code == srv.Response.INVALID_REQUEST and 'pinv' in response.message, response.message


def test_setting_a_timing_the_default_method_cannot_use_is_refused(rig):
    node = rig.start_planner({'wrench_publish_mode': 'burst', 'method': 'global'})
    result = node.set_parameters(timing='min_peak')[0]
    assert not result.successful and "parameters 'method' and 'timing'" in result.reason
    assert node.set_parameters(timing='optimal')[0].successful


# ------------------------------------------------------------------ command line


def test_cli_plans_every_timing_for_fixed_and_draws_the_timing_figure(tmp_path, capsys):
    code = cli.main(['--method', 'fixed', '--cost', 'force', '--timing', 'optimal,min_peak', '--out', str(tmp_path)])
    out, err = capsys.readouterr()
    assert code == 0, err
    names = {p.name for p in tmp_path.iterdir()}
    assert {'fixed_optimal_force.csv', 'fixed_optimal_force.json', 'fixed_min_peak_force.csv',
            'timing_laws_force.png'} <= names
    blob = (tmp_path / 'timing_laws_force.png').read_bytes()
    assert blob[:8] == PNG_MAGIC and len(blob) > 40_000
    rows = [line.split() for line in out.splitlines() if line.startswith('fixed/')]
    assert [r[:2] for r in rows] == [['fixed/optimal', 'force'], ['fixed/min_peak', 'force']]
    assert float(rows[1][2]) <= 8.96


def test_cli_time_optimal_with_a_force_limit(tmp_path, capsys):
    import json

    code = cli.main(['--method', 'fixed', '--cost', 'force', '--timing', 'time_optimal', '--max-base-force', '10',
                     '--out', str(tmp_path), '--no-plots'])
    out, err = capsys.readouterr()
    assert code == 0, err

    data = json.loads((tmp_path / 'fixed_time_optimal_force.json').read_text())
    assert data['points'][-1]['t'] == data['duration'] == pytest.approx(1.9004, abs=1e-4)
    assert data['timing'] == 'time_optimal'
    assert max(math.hypot(*w['force']) for w in data['base_wrench']) <= 10.0 * 1.001


def test_cli_unsupported_pair_is_a_usage_error_and_skips_are_noted(tmp_path, capsys):
    code = cli.main(['--method', 'local', '--timing', 'optimal', '--out', str(tmp_path)])
    _, err = capsys.readouterr()
    assert code == 2 and err.strip().count('\n') == 0 and "not 'local'" in err
    code = cli.main(['--method', 'fixed,local', '--cost', 'force', '--timing', 'cycloid,min_peak', '--out',
                     str(tmp_path), '--no-plots'])
    _, err = capsys.readouterr()
    assert code == 0 and 'skipped local/min_peak' in err
