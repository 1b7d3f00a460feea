"""Arm inverse kinematics: damped least squares on MuJoCo's site Jacobian, warm-started.

One solver per arm, on its own ``MjData`` (the simulation's state is never touched): set the
arm's joints, ``mj_kinematics`` + ``mj_comPos`` (all that ``mj_jacSite`` needs), read the grasp
site, one damped step ``J^T (J J^T + lambda^2 I)^-1 e`` plus a null-space pull towards the home
posture, joints kept inside their limits. Targets move little between ticks, so a warm start
from the last solution converges in one to three iterations (``apollo_sim_notes.md``: 0.11 ms
per tick for a target moving +-5 cm).

The iteration works in place on preallocated arrays and factors ``J J^T + lambda^2 I`` with
MuJoCo's Cholesky: on 6x7 matrices numpy's per-call cost, not the arithmetic, is what a solve
costs.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

DAMPING = 0.05        # lambda, m
NULL_GAIN = 0.08      # fraction of the home error pulled per iteration, in the null space
MAX_STEP = 0.25       # rad, largest joint change per iteration
ROT_WEIGHT = 0.35     # m per rad: how much an orientation error counts against a position error


class ArmIK:
    """Inverse kinematics of one arm's grasp site."""

    def __init__(self, model: mujoco.MjModel, side: str, home: np.ndarray, margin: float = 0.03) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        s = side[0]
        self.site = model.site(f"{s}_grasp").id
        joints = [model.joint(f"{s}_a{i + 1}").id for i in range(7)]
        self.qadr = np.array([model.jnt_qposadr[j] for j in joints])
        self.dadr = np.array([model.jnt_dofadr[j] for j in joints])
        if np.any(np.diff(self.qadr) != 1) or np.any(np.diff(self.dadr) != 1):
            raise ValueError(f"{side} arm: the joints' coordinates must be consecutive")
        q0, v0 = int(self.qadr[0]), int(self.dadr[0])
        self.lower = model.jnt_range[joints, 0] + margin
        self.upper = model.jnt_range[joints, 1] - margin
        self.home = np.asarray(home, dtype=float)
        self.iterations = 0  # total, for the benchmark
        # Views and work arrays, allocated once.
        self._qpos = self.data.qpos[q0:q0 + 7]
        self._site_pos = self.data.site_xpos[self.site]
        self._site_mat = self.data.site_xmat[self.site]
        self._jac_full = np.zeros((6, model.nv))
        self._jacp, self._jacr = self._jac_full[:3], self._jac_full[3:]
        self._jac = {3: self._jac_full[:3, v0:v0 + 7], 6: self._jac_full[:, v0:v0 + 7]}
        self._gram = {k: np.zeros((k, k)) for k in (3, 6)}
        self._damping = {k: np.eye(k) * DAMPING ** 2 for k in (3, 6)}
        self._err = {k: np.zeros(k) for k in (3, 6)}
        self._rhs = {k: np.zeros(k) for k in (3, 6)}
        self._y = {k: np.zeros(k) for k in (3, 6)}
        self._q = np.zeros(7)
        self._pull = np.zeros(7)
        self._dq = np.zeros(7)
        self._size = np.zeros(7)

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grasp-site position and rotation matrix for arm joints ``q``."""
        self._qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)
        return self._site_pos.copy(), self._site_mat.reshape(3, 3).copy()

    def solve(self, q0: np.ndarray, position, approach=None, iterations: int = 8,
              tolerance: float = 1e-3, weight: float = ROT_WEIGHT) -> tuple[np.ndarray, float]:
        """Joints that bring the grasp site to ``position`` (and the hand's approach axis, the site's
        z, along the unit vector ``approach``, if given), starting from ``q0``; and the remaining
        error (m, orientation weighted by ``weight`` m per rad)."""
        m, d = self.model, self.data
        q = self._q
        np.asarray(q0, dtype=float).clip(self.lower, self.upper, out=q)
        tx, ty, tz = (float(v) for v in position)
        k = 3 if approach is None else 6
        firm = approach is not None and weight >= 0.1 * ROT_WEIGHT  # else a preference: stop on position
        if approach is not None:
            ax, ay, az = (float(v) for v in approach)
        jac, gram, e, rhs, y = self._jac[k], self._gram[k], self._err[k], self._rhs[k], self._y[k]
        damping, lower, upper = self._damping[k], self.lower, self.upper
        pull, dq, size, qpos, x, z = self._pull, self._dq, self._size, self._qpos, self._site_pos, self._site_mat
        error = math.inf
        for _ in range(iterations):
            qpos[:] = q
            mujoco.mj_kinematics(m, d)
            ex, ey, ez = tx - x[0], ty - x[1], tz - x[2]
            error = math.sqrt(ex * ex + ey * ey + ez * ez)
            e[0], e[1], e[2] = ex, ey, ez
            if k == 6:
                zx, zy, zz = z[2], z[5], z[8]
                wx, wy, wz = weight * (zy * az - zz * ay), weight * (zz * ax - zx * az), weight * (zx * ay - zy * ax)
                e[3], e[4], e[5] = wx, wy, wz
                if firm:
                    error = math.sqrt(error * error + wx * wx + wy * wy + wz * wz)
            if error < tolerance:
                break
            self.iterations += 1
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, self._jacp, self._jacr if k == 6 else None, self.site)
            if k == 6:
                jac[3:] *= weight
            # Damped least squares with a null-space pull n towards home: dq = J+ (e - J n) + n.
            np.subtract(self.home, q, out=pull)
            pull *= NULL_GAIN
            np.dot(jac, pull, out=rhs)
            np.subtract(e, rhs, out=rhs)
            np.dot(jac, jac.T, out=gram)
            np.add(gram, damping, out=gram)
            mujoco.mju_cholFactor(gram, 0.0)
            mujoco.mju_cholSolve(y, gram, rhs)
            np.dot(jac.T, y, out=dq)
            dq += pull
            step = float(np.abs(dq, out=size).max())
            if step > MAX_STEP:
                dq *= MAX_STEP / step
            q += dq
            q.clip(lower, upper, out=q)
        return q.copy(), error
