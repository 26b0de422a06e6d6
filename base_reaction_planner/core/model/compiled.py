"""Compiled kernels (Numba) for the global method's inner loop, the NumPy code their reference.

:func:`frames` does what :func:`.kinematics.chain_frames` does (the body
frames of many configurations, real or complex: the complex-step tangents
of the optimiser's derivatives are most of its calls). :func:`path_outputs` does what :meth:`..redundancy.Resolver.rates` followed by
:func:`.newton_euler.inverse_dynamics_of_motion` does for many rate variants
at given frames: q̇ from eq. (19), q̈ from eq. (20) with J̇q̇ from the forward
recursion, then Newton–Euler's base wrench and joint efforts. The
optimiser evaluates these for 15–40 variants of every node at every
iteration, and in NumPy the work is dominated by per-call overhead on
3-vectors; one compiled loop over the rows is about ten times faster.

Numba is optional: without it (or with ``BASE_REACTION_PLANNER_NUMBA=0``)
the NumPy path runs, and the tests compare the two on random states, real
and complex (complex-step derivatives pass through both). It is imported on
first use only (importing the core loads nothing beyond numpy and scipy);
the compiled code is cached on disk, so the one-off compilation (a few
seconds) happens once per installation.
"""

from __future__ import annotations

import importlib.util
import os
import threading
import weakref
from functools import cache, wraps

import numpy as np

from base_reaction_planner.core.model.kinematics import ChainFrames, axis_skews

ENV = "BASE_REACTION_PLANNER_NUMBA"
_COMPILING = threading.RLock()  # one thread compiles (or loads) the kernels; re-entrant: loaders call each other


def compile_once(load):
    """``load`` (a module's kernel loader, which rebinds its functions to compiled ones) run once per
    process, also when several threads ask at once (the node's warm-up and its first requests): a second
    run would compile the already compiled functions again, which Numba refuses."""
    done: list = []

    @wraps(load)
    def once():
        if not done:
            with _COMPILING:
                if not done:
                    done.append(load())
        return done[0]

    return once


def enabled() -> bool:
    """Whether the compiled kernel is used (Numba installed and not switched off by the environment)."""
    return os.environ.get(ENV, "1") != "0" and _installed()


@cache
def _installed() -> bool:
    return importlib.util.find_spec("numba") is not None


def _cross(a0, a1, a2, b0, b1, b2):
    return a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0


def _joint_velocities(n, k, jn_inv, jr, v, qdr, red, non, qd, rhs):
    """Eq. (19) at node n, rate row k: q̇_n = J_n⁻¹ (v − J_r q̇_r), into ``qd``."""
    nr, nn = red.shape[0], non.shape[0]
    for i in range(nr):
        qd[red[i]] = qdr[k, i]
    for d in range(3):
        total = v[n, d]
        for i in range(nr):
            total -= jr[n, d, i] * qdr[k, i]
        rhs[d] = total
    for i in range(nn):
        qd[non[i]] = jn_inv[n, i, 0] * rhs[0] + jn_inv[n, i, 1] * rhs[1] + jn_inv[n, i, 2] * rhs[2]


def _forward_recursion(n, axes, org, rev, qd, qdd, w, wd, vel, acc):
    """Angular velocity ω, its rate ω̇, and the joint-frame origins' velocity and acceleration, base outwards
    (row i + 1: after joint i), at node n for rates (q̇, q̈)."""
    m = axes.shape[1]
    for d in range(3):
        w[0, d] = 0.0
        wd[0, d] = 0.0
        vel[0, d] = 0.0
        acc[0, d] = 0.0
    for i in range(m):
        z0, z1, z2 = axes[n, i, 0], axes[n, i, 1], axes[n, i, 2]
        l0 = org[n, i + 1, 0] - org[n, i, 0]
        l1 = org[n, i + 1, 1] - org[n, i, 1]
        l2 = org[n, i + 1, 2] - org[n, i, 2]
        p0, p1, p2 = w[i, 0], w[i, 1], w[i, 2]
        c0, c1, c2 = _cross(p0, p1, p2, l0, l1, l2)
        e0, e1, e2 = _cross(wd[i, 0], wd[i, 1], wd[i, 2], l0, l1, l2)
        f0, f1, f2 = _cross(p0, p1, p2, c0, c1, c2)
        vel[i + 1, 0] = vel[i, 0] + c0
        vel[i + 1, 1] = vel[i, 1] + c1
        vel[i + 1, 2] = vel[i, 2] + c2
        acc[i + 1, 0] = acc[i, 0] + e0 + f0
        acc[i + 1, 1] = acc[i, 1] + e1 + f1
        acc[i + 1, 2] = acc[i, 2] + e2 + f2
        g0, g1, g2 = _cross(p0, p1, p2, z0 * qd[i], z1 * qd[i], z2 * qd[i])
        if rev[i]:
            w[i + 1, 0] = p0 + z0 * qd[i]
            w[i + 1, 1] = p1 + z1 * qd[i]
            w[i + 1, 2] = p2 + z2 * qd[i]
            wd[i + 1, 0] = wd[i, 0] + z0 * qdd[i] + g0
            wd[i + 1, 1] = wd[i, 1] + z1 * qdd[i] + g1
            wd[i + 1, 2] = wd[i, 2] + z2 * qdd[i] + g2
        else:
            w[i + 1, 0], w[i + 1, 1], w[i + 1, 2] = p0, p1, p2
            wd[i + 1, 0], wd[i + 1, 1], wd[i + 1, 2] = wd[i, 0], wd[i, 1], wd[i, 2]
            vel[i + 1, 0] += z0 * qd[i]
            vel[i + 1, 1] += z1 * qd[i]
            vel[i + 1, 2] += z2 * qd[i]
            acc[i + 1, 0] += 2.0 * g0 + z0 * qdd[i]
            acc[i + 1, 1] += 2.0 * g1 + z1 * qdd[i]
            acc[i + 1, 2] += 2.0 * g2 + z2 * qdd[i]


def _joint_accelerations(n, k, tool, a, jn_inv, jr, qddr, red, non, w, wd, acc, qdd, rhs):
    """Eq. (20) at node n, rate row k: q̈_n = J_n⁻¹ (v̇ − J̇q̇ − J_r q̈_r), J̇q̇ the tool point's acceleration of
    the recursion run with q̈ = 0; into ``qdd``."""
    m = w.shape[0] - 1
    nr, nn = red.shape[0], non.shape[0]
    s0, s1, s2 = tool[n, 0], tool[n, 1], tool[n, 2]
    t0, t1, t2 = _cross(w[m, 0], w[m, 1], w[m, 2], s0, s1, s2)
    u0, u1, u2 = _cross(w[m, 0], w[m, 1], w[m, 2], t0, t1, t2)
    x0, x1, x2 = _cross(wd[m, 0], wd[m, 1], wd[m, 2], s0, s1, s2)
    rhs[0] = a[n, 0] - (acc[m, 0] + x0 + u0)
    rhs[1] = a[n, 1] - (acc[m, 1] + x1 + u1)
    rhs[2] = a[n, 2] - (acc[m, 2] + x2 + u2)
    for i in range(nr):
        qdd[red[i]] = qddr[k, i]
        for d in range(3):
            rhs[d] -= jr[n, d, i] * qddr[k, i]
    for i in range(nn):
        qdd[non[i]] = jn_inv[n, i, 0] * rhs[0] + jn_inv[n, i, 1] * rhs[1] + jn_inv[n, i, 2] * rhs[2]


def _body_wrenches(n, rot, org, coms, masses, inertias, gravity, w, wd, acc, force, moment):
    """Newton–Euler per body at node n: F = m (a_c − g), and the moment of F about the base origin plus
    I ω̇ + ω × I ω (about the centre of mass), base frame."""
    m = masses.shape[0]
    for i in range(m):
        b = i + 1
        r00, r01, r02 = rot[n, b, 0, 0], rot[n, b, 0, 1], rot[n, b, 0, 2]
        r10, r11, r12 = rot[n, b, 1, 0], rot[n, b, 1, 1], rot[n, b, 1, 2]
        r20, r21, r22 = rot[n, b, 2, 0], rot[n, b, 2, 1], rot[n, b, 2, 2]
        h0, h1, h2 = coms[i, 0], coms[i, 1], coms[i, 2]
        s0 = r00 * h0 + r01 * h1 + r02 * h2
        s1 = r10 * h0 + r11 * h1 + r12 * h2
        s2 = r20 * h0 + r21 * h1 + r22 * h2
        p0, p1, p2 = w[b, 0], w[b, 1], w[b, 2]
        t0, t1, t2 = _cross(p0, p1, p2, s0, s1, s2)
        u0, u1, u2 = _cross(p0, p1, p2, t0, t1, t2)
        x0, x1, x2 = _cross(wd[b, 0], wd[b, 1], wd[b, 2], s0, s1, s2)
        mass = masses[i]
        fx = mass * (acc[b, 0] + x0 + u0 - gravity[0])
        fy = mass * (acc[b, 1] + x1 + u1 - gravity[1])
        fz = mass * (acc[b, 2] + x2 + u2 - gravity[2])
        # I ω and I ω̇ in the base frame as R (I_body (Rᵀ ·))
        bw0 = r00 * p0 + r10 * p1 + r20 * p2
        bw1 = r01 * p0 + r11 * p1 + r21 * p2
        bw2 = r02 * p0 + r12 * p1 + r22 * p2
        q0, q1, q2 = wd[b, 0], wd[b, 1], wd[b, 2]
        ba0 = r00 * q0 + r10 * q1 + r20 * q2
        ba1 = r01 * q0 + r11 * q1 + r21 * q2
        ba2 = r02 * q0 + r12 * q1 + r22 * q2
        iw0 = inertias[i, 0, 0] * bw0 + inertias[i, 0, 1] * bw1 + inertias[i, 0, 2] * bw2
        iw1 = inertias[i, 1, 0] * bw0 + inertias[i, 1, 1] * bw1 + inertias[i, 1, 2] * bw2
        iw2 = inertias[i, 2, 0] * bw0 + inertias[i, 2, 1] * bw1 + inertias[i, 2, 2] * bw2
        ia0 = inertias[i, 0, 0] * ba0 + inertias[i, 0, 1] * ba1 + inertias[i, 0, 2] * ba2
        ia1 = inertias[i, 1, 0] * ba0 + inertias[i, 1, 1] * ba1 + inertias[i, 1, 2] * ba2
        ia2 = inertias[i, 2, 0] * ba0 + inertias[i, 2, 1] * ba1 + inertias[i, 2, 2] * ba2
        sp0 = r00 * iw0 + r01 * iw1 + r02 * iw2
        sp1 = r10 * iw0 + r11 * iw1 + r12 * iw2
        sp2 = r20 * iw0 + r21 * iw1 + r22 * iw2
        g0, g1, g2 = _cross(p0, p1, p2, sp0, sp1, sp2)
        n0 = r00 * ia0 + r01 * ia1 + r02 * ia2 + g0
        n1 = r10 * ia0 + r11 * ia1 + r12 * ia2 + g1
        n2 = r20 * ia0 + r21 * ia1 + r22 * ia2 + g2
        c0 = org[n, b, 0] + s0
        c1 = org[n, b, 1] + s1
        c2 = org[n, b, 2] + s2
        k0, k1, k2 = _cross(c0, c1, c2, fx, fy, fz)
        force[i, 0], force[i, 1], force[i, 2] = fx, fy, fz
        moment[i, 0], moment[i, 1], moment[i, 2] = k0 + n0, k1 + n1, k2 + n2


def _base_wrench_and_efforts(n, k, axes, points, rev, force, moment, out):
    """Backward sums at node n: what body i and those outboard of it carry (moments about the base origin);
    joint i's effort is their projection on its axis, the base wrench minus their total. Into row k of out."""
    m = force.shape[0]
    f0 = f1 = f2 = 0.0 * force[0, 0]
    m0 = m1 = m2 = 0.0 * force[0, 0]
    for i in range(m - 1, -1, -1):
        f0 += force[i, 0]
        f1 += force[i, 1]
        f2 += force[i, 2]
        m0 += moment[i, 0]
        m1 += moment[i, 1]
        m2 += moment[i, 2]
        z0, z1, z2 = axes[n, i, 0], axes[n, i, 1], axes[n, i, 2]
        if rev[i]:
            j0, j1, j2 = _cross(points[n, i, 0], points[n, i, 1], points[n, i, 2], f0, f1, f2)
            out[k, 6 + 3 * m + i] = z0 * (m0 - j0) + z1 * (m1 - j1) + z2 * (m2 - j2)
        else:
            out[k, 6 + 3 * m + i] = z0 * f0 + z1 * f1 + z2 * f2
    out[k, 0], out[k, 1], out[k, 2] = -f0, -f1, -f2
    out[k, 3], out[k, 4], out[k, 5] = -m0, -m1, -m2


def _recursion_work(m, like):
    """Zeroed work arrays of the recursions for m joints, of ``like``'s dtype: q̇, q̈ (m); ω, ω̇, v, a of the
    bodies and the base (m + 1, 3); body forces and moments (m, 3); a 3-vector."""
    dtype = like.dtype
    return (np.zeros(m, dtype), np.zeros(m, dtype), np.zeros((m + 1, 3), dtype), np.zeros((m + 1, 3), dtype),
            np.zeros((m + 1, 3), dtype), np.zeros((m + 1, 3), dtype), np.zeros((m, 3), dtype),
            np.zeros((m, 3), dtype), np.zeros(3, dtype))


def _kernel(frames, path, rates, joints, bodies, out):
    """Fill ``out`` (rows, 6 + 4m) with [F₀, N₀, q, q̇, q̈, τ] per row; see the module docstring.

    ``frames`` = (rotations, origins, axes, joint points, tool offsets) per node; ``path`` = (J_n⁻¹, J_r,
    v, v̇) per node; ``rates`` = (node of each row, q̇_r, q̈_r per row, q per node); ``joints`` = (revolute
    flags, redundant and non-redundant indices); ``bodies`` = (masses, centres of mass, inertias, gravity).
    """
    rot, org, axes, points, tool = frames
    jn_inv, jr, v, a = path
    node, qdr, qddr, q = rates
    rev, red, non = joints
    masses, coms, inertias, gravity = bodies
    m = axes.shape[1]
    qd, qdd, w, wd, vel, acc, force, moment, rhs = _recursion_work(m, out)
    for k in range(node.shape[0]):
        n = node[k]
        _joint_velocities(n, k, jn_inv, jr, v, qdr, red, non, qd, rhs)
        for i in range(m):
            qdd[i] = 0.0
        _forward_recursion(n, axes, org, rev, qd, qdd, w, wd, vel, acc)  # q̈ = 0: J̇q̇
        _joint_accelerations(n, k, tool, a, jn_inv, jr, qddr, red, non, w, wd, acc, qdd, rhs)
        _forward_recursion(n, axes, org, rev, qd, qdd, w, wd, vel, acc)  # with q̈ of eq. (20)
        _body_wrenches(n, rot, org, coms, masses, inertias, gravity, w, wd, acc, force, moment)
        _base_wrench_and_efforts(n, k, axes, points, rev, force, moment, out)
        for i in range(m):
            out[k, 6 + i] = q[n, i]
            out[k, 6 + m + i] = qd[i]
            out[k, 6 + 2 * m + i] = qdd[i]


def _frames_row(k, q, base_rot, base_org, place_rot, place_org, axis, rev, skew, skew2, tool_local,
                rot, org, axes, points, tool, jr):
    """The frames of row k of q (N, m) into row k of the outputs (Rodrigues per joint); ``jr`` a 3 × 3 work array."""
    m = q.shape[1]
    for a in range(3):
        org[k, 0, a] = base_org[a]
        for b in range(3):
            rot[k, 0, a, b] = base_rot[a, b]
    for i in range(m):
        for a in range(3):
            for b in range(3):
                jr[a, b] = rot[k, i, a, 0] * place_rot[i, 0, b] + rot[k, i, a, 1] * place_rot[i, 1, b] \
                    + rot[k, i, a, 2] * place_rot[i, 2, b]
        for a in range(3):
            points[k, i, a] = org[k, i, a] + rot[k, i, a, 0] * place_org[i, 0] + rot[k, i, a, 1] * place_org[i, 1] \
                + rot[k, i, a, 2] * place_org[i, 2]
            axes[k, i, a] = jr[a, 0] * axis[i, 0] + jr[a, 1] * axis[i, 1] + jr[a, 2] * axis[i, 2]
        if rev[i]:
            s, c = np.sin(q[k, i]), np.cos(q[k, i])
            for a in range(3):
                for b in range(3):
                    rk = jr[a, 0] * skew[i, 0, b] + jr[a, 1] * skew[i, 1, b] + jr[a, 2] * skew[i, 2, b]
                    rk2 = jr[a, 0] * skew2[i, 0, b] + jr[a, 1] * skew2[i, 1, b] + jr[a, 2] * skew2[i, 2, b]
                    rot[k, i + 1, a, b] = jr[a, b] + s * rk + (1.0 - c) * rk2
                org[k, i + 1, a] = points[k, i, a]
        else:
            for a in range(3):
                for b in range(3):
                    rot[k, i + 1, a, b] = jr[a, b]
                org[k, i + 1, a] = points[k, i, a] + axes[k, i, a] * q[k, i]
    for a in range(3):
        tool[k, a] = rot[k, m, a, 0] * tool_local[0] + rot[k, m, a, 1] * tool_local[1] \
            + rot[k, m, a, 2] * tool_local[2]


def _frames_kernel(q, base_rot, base_org, place_rot, place_org, axis, rev, skew, skew2, tool_local,
                   rot, org, axes, points, tool):
    """Fill the frames of every row of q (N, m); see :func:`.kinematics.chain_frames` (Rodrigues per joint)."""
    jr = np.zeros((3, 3), rot.dtype)
    for k in range(q.shape[0]):
        _frames_row(k, q, base_rot, base_org, place_rot, place_org, axis, rev, skew, skew2, tool_local,
                    rot, org, axes, points, tool, jr)


@compile_once
def _compiled():
    """The kernels compiled by Numba (imported here, on first use)."""
    import numba  # noqa: PLC0415 - optional, and heavy: only when the kernel is used

    global _cross, _joint_velocities, _forward_recursion, _joint_accelerations, _body_wrenches
    global _base_wrench_and_efforts, _frames_row, _recursion_work, _kernel
    _cross = numba.njit(cache=True, inline="always")(_cross)
    _joint_velocities, _forward_recursion, _joint_accelerations, _body_wrenches, _base_wrench_and_efforts = (
        numba.njit(cache=True)(f) for f in (_joint_velocities, _forward_recursion, _joint_accelerations,
                                            _body_wrenches, _base_wrench_and_efforts))
    _frames_row = numba.njit(cache=True)(_frames_row)
    _recursion_work = numba.njit(cache=True)(_recursion_work)
    _kernel = numba.njit(cache=True)(_kernel)
    return _kernel, numba.njit(cache=True)(_frames_kernel)


_CHAIN_DATA: dict[int, tuple] = {}


def _cached(chain, build):
    """``build(chain)``, computed once per chain object (kept while the chain lives; chains are immutable)."""
    key = (id(chain), build.__name__)
    entry = _CHAIN_DATA.get(key)
    if entry is None or entry[0]() is not chain:
        entry = (weakref.ref(chain, lambda _ref, key=key: _CHAIN_DATA.pop(key, None)), build(chain))
        _CHAIN_DATA[key] = entry
    return entry[1]


def _build_joint_data(chain) -> tuple[np.ndarray, ...]:
    place = np.array([link.placement for link in chain.links], dtype=float).reshape(-1, 4, 4)
    axis = np.array([link.axis for link in chain.links], dtype=float).reshape(-1, 3)
    skews = [axis_skews(k) for k in axis]
    return (np.ascontiguousarray(place[:, :3, :3]), np.ascontiguousarray(place[:, :3, 3]), axis,
            np.asarray(chain.is_revolute, dtype=np.bool_), np.array([k for k, _ in skews]).reshape(-1, 3, 3),
            np.array([k2 for _, k2 in skews]).reshape(-1, 3, 3))


def _joint_data(chain) -> tuple[np.ndarray, ...]:
    """(placement rotations, placement offsets, axes, revolute flags, K, K²) per joint, contiguous."""
    return _cached(chain, _build_joint_data)


def _build_kinematics(chain) -> tuple[np.ndarray, ...]:
    place_rot, place_org, axis, rev, skew, skew2 = _joint_data(chain)
    return (np.ascontiguousarray(chain.base_transform[:3, :3]), np.ascontiguousarray(chain.base_transform[:3, 3]),
            place_rot, place_org, axis, rev, skew, skew2, np.ascontiguousarray(chain.tool_transform[:3, 3]))


def kinematics_data(chain) -> tuple[np.ndarray, ...]:
    """What :func:`_frames_row` takes after q: (base rotation, base origin, placement rotations and offsets,
    axes, revolute flags, K, K², tool point in the last body), contiguous, once per chain."""
    return _cached(chain, _build_kinematics)


def _build_bodies(chain) -> tuple[np.ndarray, ...]:
    return (np.ascontiguousarray(chain.masses, dtype=float), np.ascontiguousarray(chain.centres_of_mass, dtype=float),
            np.ascontiguousarray(chain.inertias, dtype=float), np.ascontiguousarray(chain.gravity, dtype=float))


def body_data(chain) -> tuple[np.ndarray, ...]:
    """(masses, centres of mass, inertias, gravity) as :func:`_body_wrenches` takes them, once per chain."""
    return _cached(chain, _build_bodies)


def frames(chain, q: np.ndarray) -> ChainFrames:
    """:func:`.kinematics.chain_frames` of q (N, m), real or complex, compiled."""
    q = np.ascontiguousarray(q)
    q = q if np.iscomplexobj(q) else q.astype(float)
    n, m = q.shape
    dtype = q.dtype
    rot = np.empty((n, m + 1, 3, 3), dtype)
    org = np.empty((n, m + 1, 3), dtype)
    axes = np.empty((n, m, 3), dtype)
    points = np.empty((n, m, 3), dtype)
    tool = np.empty((n, 3), dtype)
    _compiled()[1](q, *kinematics_data(chain), rot, org, axes, points, tool)
    return ChainFrames(rot, org, axes, points, tool)


def path_outputs(chain, frames, jac, node: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                 qdr: np.ndarray, qddr: np.ndarray, red, non) -> np.ndarray:
    """[F₀, N₀, q, q̇, q̈, τ] (rows, 6 + 4m) for redundant rates (rows, r) at the frames of nodes ``node``.

    ``frames``/``jac`` (N nodes), ``q`` (N, m), ``v``/``a`` (N, 3): the path's velocity and acceleration.
    """
    # every array C-contiguous: one compiled variant of the kernel for every caller (a strided slice would
    # make Numba compile, or load, another)
    c = np.ascontiguousarray
    red, non = c(red, dtype=np.int64), c(non, dtype=np.int64)
    jn_inv = np.linalg.inv(jac[:, :, non])
    jr = c(jac[:, :, red])
    dtype = np.result_type(frames.rotations, qdr, qddr)
    out = np.empty((node.size, 6 + 4 * chain.dof), dtype=dtype)
    _compiled()[0](tuple(c(x) for x in (frames.rotations, frames.origins, frames.axes, frames.joint_points,
                                        frames.tool_offset)),
                   (c(jn_inv), jr, c(v, dtype=dtype), c(a, dtype=dtype)),
                   (c(node, dtype=np.int64), c(qdr, dtype=dtype), c(qddr, dtype=dtype), c(q, dtype=dtype)),
                   (c(chain.is_revolute), red, non), body_data(chain), out)
    return out
