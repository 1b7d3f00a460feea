"""Arm inverse kinematics: damped least squares on MuJoCo's site Jacobian, warm-started.

One solver per arm, on its own ``MjData`` (the simulation's state is never touched): set the
arm's joints, ``mj_kinematics`` + ``mj_comPos``, read the grasp site, ``mj_jacSite``, one
damped step ``J^T (J J^T + lambda^2 I)^-1 e`` plus a null-space pull towards the home
posture, joints kept inside their limits. Targets move little between ticks, so a warm start
from the last solution converges in two or three iterations (``apollo_sim_notes.md``:
0.11 ms per tick for a target moving +-5 cm).
"""

from __future__ import annotations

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
        self.lower = model.jnt_range[joints, 0] + margin
        self.upper = model.jnt_range[joints, 1] - margin
        self.home = np.asarray(home, dtype=float)
        self._jacp = np.zeros((3, model.nv))
        self._jacr = np.zeros((3, model.nv))
        self._eye3 = np.eye(3) * DAMPING ** 2
        self._eye6 = np.eye(6) * DAMPING ** 2
        self.iterations = 0  # total, for the benchmark

    def forward(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grasp-site position and rotation matrix for arm joints ``q``."""
        d = self.data
        d.qpos[self.qadr] = q
        mujoco.mj_kinematics(self.model, d)
        return d.site_xpos[self.site].copy(), d.site_xmat[self.site].reshape(3, 3).copy()

    def solve(self, q0: np.ndarray, position, approach=None, iterations: int = 8,
              tolerance: float = 1e-3, weight: float = ROT_WEIGHT) -> tuple[np.ndarray, float]:
        """Joints that bring the grasp site to ``position`` (and the hand's approach axis, the site's
        z, along the unit vector ``approach``, if given), starting from ``q0``; and the remaining
        error (m, orientation weighted by ``weight`` m per rad)."""
        m, d = self.model, self.data
        q = np.clip(np.asarray(q0, dtype=float), self.lower, self.upper)
        target = np.asarray(position, dtype=float)
        firm = approach is not None and weight >= 0.1 * ROT_WEIGHT  # else a preference: stop on position
        if approach is not None:
            ax, ay, az = (float(v) for v in approach)
        error = np.inf
        site, dadr = self.site, self.dadr
        for _ in range(iterations):
            d.qpos[self.qadr] = q
            mujoco.mj_kinematics(m, d)
            mujoco.mj_comPos(m, d)
            e = target - d.site_xpos[site]
            error = float(np.sqrt(e @ e))
            if approach is not None:
                z = d.site_xmat[site]
                zx, zy, zz = z[2], z[5], z[8]
                w = weight * np.array((zy * az - zz * ay, zz * ax - zx * az, zx * ay - zy * ax))
                e = np.concatenate((e, w))
                if firm:
                    error = float(np.sqrt(e @ e))
            if error < tolerance:
                break
            self.iterations += 1
            mujoco.mj_jacSite(m, d, self._jacp, self._jacr if approach is not None else None, site)
            if approach is not None:
                jac = np.concatenate((self._jacp[:, dadr], weight * self._jacr[:, dadr]))
                eye = self._eye6
            else:
                jac = self._jacp[:, dadr]
                eye = self._eye3
            # Damped least squares with a null-space pull n towards home: dq = J+ (e - J n) + n.
            n = NULL_GAIN * (self.home - q)
            dq = jac.T @ np.linalg.solve(jac @ jac.T + eye, e - jac @ n) + n
            step = float(np.max(np.abs(dq)))
            if step > MAX_STEP:
                dq *= MAX_STEP / step
            q = np.clip(q + dq, self.lower, self.upper)
        return q, error
