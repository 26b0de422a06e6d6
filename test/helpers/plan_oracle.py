"""Independent checks of a planned motion (a helper, not a test), shared by the core and the service fuzz.

Everything is recomputed from the returned samples (t, q, q̇, q̈) with
Pinocchio on a model built from the chain's DH table (test/core/model/test_newton_euler.py)
and from the line's geometry, never with the planner's own kinematics or
dynamics:

* the base wrench is Pinocchio's RNEA of (q, q̇, q̈);
* q, q̇, q̈ agree with each other between samples (Hermite / trapezoid
  residuals), except across the velocity jumps and acceleration steps the
  plan declares, which are allowed exactly what they explain;
* the end effector (Pinocchio's FK) is on the segment start → goal, starts at
  the start, ends at the goal, and its velocity and acceleration (Pinocchio's
  classical ones) point along the line: this catches a dropped J̇ q̇;
* both ends at rest, unless the method (``report``) declares otherwise;
* every sample within the position and velocity limits.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from helpers.pinocchio_oracle import pin_base_reaction, pinocchio_model

LINE_TOLERANCE = 1e-9  # [m]: |E − line|, |E(0) − r_i|, |E(T) − r_f| (the planner tracks to ik_tolerance 1e-10)
REST_TOLERANCE = 1e-9  # [rad/s | m/s] at both ends
WRENCH_TOLERANCE = 1e-9  # relative to max(1, largest wrench component)
POSITION_RESIDUAL = 1e-3  # Hermite residual of q relative to h · max|q̇|
VELOCITY_RESIDUAL = 0.15  # trapezoid residual of q̇ relative to h · max|q̈|
ABSOLUTE_RESIDUAL = 1e-9  # floor for both [rad | m, rad/s | m/s]: the IK solves q_n to 1e-10 m


@dataclass
class Motion:
    """A returned motion: samples, the wrench on the base, and what the method declares about it."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    force: np.ndarray
    moment: np.ndarray
    start_positions: np.ndarray  # q₀: r_i is Pinocchio's FK of it
    goal: np.ndarray  # r_f [m]
    at_rest: bool = True  # both ends at rest (all but `report`)
    jump_times: tuple[float, ...] = ()  # velocity jumps (the sample at one carries the later side)
    acceleration_step: float = 0.0  # largest declared |Δq̈| of one step (`local`)
    acceleration_step_times: tuple[float, ...] | None = None  # where; None: anywhere
    failures: list[str] = field(default_factory=list)


class Oracle:
    """Pinocchio model of one DH table (``nasa_4dof`` or ``seven_dof``) plus the chain's limits."""

    def __init__(self, dh_name: str, chain):
        self.chain = chain
        self.model, tool = pinocchio_model(dh_name, chain.gravity)
        self.tool = self.model.addFrame(pin.Frame("tool", self.model.njoints - 1, tool, pin.FrameType.OP_FRAME))
        self.data = self.model.createData()

    def end_effector(self, q, qd, qdd):
        """(E, Ė, Ë) by Pinocchio: position, velocity and classical acceleration of the tool point."""
        m, d = self.model, self.data
        pin.forwardKinematics(m, d, q, qd, qdd)
        pin.updateFramePlacements(m, d)
        frame = pin.LOCAL_WORLD_ALIGNED
        return (d.oMf[self.tool].translation.copy(), pin.getFrameVelocity(m, d, self.tool, frame).linear.copy(),
                pin.getFrameClassicalAcceleration(m, d, self.tool, frame).linear.copy())

    def check(self, motion: Motion) -> list[str]:
        """Every property of the module doc; the list of what failed (empty: all hold)."""
        out = []
        t, q, qd, qdd = motion.t, motion.q, motion.qd, motion.qdd
        n = t.size
        if n < 2 or not np.all(np.diff(t) > 0.0):
            return [f"times are not strictly increasing ({n} samples)"]
        for name in ("q", "qd", "qdd", "force", "moment"):
            if not np.all(np.isfinite(getattr(motion, name))):
                out.append(f"{name} has non-finite values")
        if out:
            return out
        # the wrench: Pinocchio's RNEA of the samples
        pin_f = np.empty((n, 3))
        pin_n = np.empty((n, 3))
        ee = np.empty((n, 3, 3))
        for k in range(n):
            pin_f[k], pin_n[k], _ = pin_base_reaction(self.model, self.data, q[k], qd[k], qdd[k])
            ee[k] = self.end_effector(q[k], qd[k], qdd[k])
        scale = max(1.0, float(np.max(np.abs(pin_f))), float(np.max(np.abs(pin_n))))
        err = max(float(np.max(np.abs(pin_f - motion.force))), float(np.max(np.abs(pin_n - motion.moment))))
        if err > WRENCH_TOLERANCE * scale:
            out.append(f"wrench differs from Pinocchio's RNEA of the samples by {err:.3g} (scale {scale:.3g})")
        out += self._consistency(motion)
        zero = np.zeros(self.model.nv)
        start_point = self.end_effector(np.asarray(motion.start_positions, dtype=float), zero, zero)[0]
        out += self._line(start_point, motion.goal, ee)
        if motion.at_rest:
            for label, k in (("first", 0), ("last", -1)):
                if np.max(np.abs(qd[k])) > REST_TOLERANCE:
                    out.append(f"the {label} sample is not at rest: |q̇| = {np.max(np.abs(qd[k])):.3g}")
        chain = self.chain
        for label, values, low, high in (("position", q, chain.lower_limits, chain.upper_limits),
                                         ("velocity", qd, -chain.velocity_limits, chain.velocity_limits)):
            bad = (values < low) | (values > high)
            if bad.any():
                k, j = divmod(int(bad.argmax()), values.shape[1])
                out.append(f"{label} of joint {j} = {values[k, j]:.6g} at t = {t[k]:.4g} s is outside its limits")
        return out

    @staticmethod
    def _consistency(motion: Motion) -> list[str]:
        t, q, qd, qdd = motion.t, motion.q, motion.qd, motion.qdd
        h = np.diff(t)[:, None]
        pos = q[1:] - q[:-1] - h / 2 * (qd[:-1] + qd[1:]) - h**2 / 12 * (qdd[:-1] - qdd[1:])
        vel = qd[1:] - qd[:-1] - h / 2 * (qdd[:-1] + qdd[1:])
        vmax, amax = float(np.max(np.abs(qd))), float(np.max(np.abs(qdd)))
        pos_tol = POSITION_RESIDUAL * h * vmax + ABSOLUTE_RESIDUAL
        vel_tol = VELOCITY_RESIDUAL * h * amax + ABSOLUTE_RESIDUAL
        # declared discontinuities, in the interval (t_k, t_k+1] that holds them
        step = motion.acceleration_step
        if step > 0.0:
            if motion.acceleration_step_times is None:
                inside = np.ones(h.shape[0], dtype=bool)
            else:
                inside = _holding(t, motion.acceleration_step_times)
            pos_tol = pos_tol + np.where(inside[:, None], h**2 * step / 4, 0.0)
            vel_tol = vel_tol + np.where(inside[:, None], h * step / 2, 0.0)
        keep = ~_holding(t, motion.jump_times)
        out = []
        for label, res, tol in (("q vs q̇", pos, pos_tol), ("q̇ vs q̈", vel, vel_tol)):
            ratio = np.where(keep[:, None], np.abs(res) / tol, 0.0)
            if np.max(ratio) > 1.0:
                k, j = divmod(int(np.argmax(ratio)), ratio.shape[1])
                out.append(f"{label} disagree on [{t[k]:.6g}, {t[k + 1]:.6g}] s at joint {j}: residual "
                           f"{res[k, j]:.3g}, allowed {np.broadcast_to(tol, res.shape)[k, j]:.3g}")
        return out

    @staticmethod
    def _line(start: np.ndarray, goal: np.ndarray, ee: np.ndarray) -> list[str]:
        delta = goal - start
        length = float(np.linalg.norm(delta))
        u = delta / length if length > 0.0 else np.zeros(3)
        pos, vel, acc = ee[:, 0], ee[:, 1], ee[:, 2]
        out = []
        along = (pos - start) @ u
        off = pos - start - along[:, None] * u
        worst = float(np.max(np.linalg.norm(off, axis=1)))
        if worst > LINE_TOLERANCE:
            out.append(f"the end effector leaves the line by {worst:.3g} m")
        if np.linalg.norm(pos[0] - start) > LINE_TOLERANCE or np.linalg.norm(pos[-1] - goal) > LINE_TOLERANCE:
            out.append(f"the end effector starts {np.linalg.norm(pos[0] - start):.3g} m from the start point and "
                       f"ends {np.linalg.norm(pos[-1] - goal):.3g} m from the goal")
        if np.min(np.diff(along)) < -LINE_TOLERANCE:
            out.append("the end effector moves backwards along the line")
        # u itself is known to the rounding of two FKs over the length of the line
        direction_error = 1e-7 + 1e-14 / max(length, 1e-300)
        for label, x in (("velocity", vel), ("acceleration", acc)):
            across = x - (x @ u)[:, None] * u
            size = float(np.max(np.abs(x))) if x.size else 0.0
            bad = float(np.max(np.linalg.norm(across, axis=1)))
            if bad > direction_error * size + 1e-12:
                out.append(f"the end-effector {label} leaves the line direction by {bad:.3g} (largest {size:.3g})")
        if length > 0.0 and np.min(vel @ u) < -1e-9 * max(1.0, float(np.max(np.abs(vel)))):
            out.append("the end-effector velocity points backwards")
        return out


def _holding(t: np.ndarray, times) -> np.ndarray:
    """Per interval (t_k, t_k+1]: does it hold one of ``times`` (to 1e-9 s)?"""
    out = np.zeros(t.size - 1, dtype=bool)
    for s in times:
        out |= (t[:-1] < s - 1e-9) & (s <= t[1:] + 1e-9)
    return out


def motion_of_plan(plan) -> Motion:
    """The Motion of a core :class:`Plan` with what it declares (jumps, acceleration steps)."""
    problem = plan.problem
    steps = plan.acceleration_steps
    return Motion(plan.time, plan.positions, plan.velocities, plan.accelerations, plan.base_force, plan.base_moment,
                  problem.start_positions, problem.goal, at_rest=plan.method != "report",
                  jump_times=tuple(j.time for j in plan.jumps),
                  acceleration_step=max((s.size for s in steps), default=0.0),
                  acceleration_step_times=tuple(s.time for s in steps))


def undeclared_end_acceleration(plan) -> float:
    """How much acceleration [rad/s² | m/s²] a plan at rest at its ends commands at its first or last sample beyond
    what it declares: a step from rest at t = 0, or back to rest at T, in ``acceleration_steps`` (0 if none).

    A controller holds the arm at rest before the first and after the last point: whatever q̈ those points carry
    is a step there, and the summary must count it.
    """
    out = 0.0
    for k in (0, -1):
        t = float(plan.time[k])
        declared = [s for s in plan.acceleration_steps if abs(s.time - t) <= 1e-9]
        commanded = np.abs(plan.accelerations[k])
        if declared:
            step = declared[0]
            side = step.acceleration_after if k == 0 else step.acceleration_before
            rest = step.acceleration_before if k == 0 else step.acceleration_after
            out = max(out, float(np.max(np.abs(side - plan.accelerations[k]))), float(np.max(np.abs(rest))))
            if plan.summary.max_acceleration_step < step.size * (1 - 1e-12):
                out = max(out, step.size)
        else:
            out = max(out, float(np.max(commanded)))
    return out
