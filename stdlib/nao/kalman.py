"""A constant-velocity Kalman filter over a planar position (for the ``filter`` leaf)."""

from __future__ import annotations


class ConstantVelocityKalman:
    """State (x, y, vx, vy); measurements (x, y). Plain Python: 4x4 matrices are small."""

    def __init__(self, process_noise: float, measurement_noise: float) -> None:
        self.q = process_noise ** 2
        self.r = measurement_noise ** 2
        self.state = [0.0, 0.0, 0.0, 0.0]
        self.cov = [[1e3 if i == j else 0.0 for j in range(4)] for i in range(4)]
        self.time: float | None = None
        self.initialised = False

    @property
    def position(self) -> tuple[float, float]:
        return self.state[0], self.state[1]

    def predict(self, now: float) -> None:
        if self.time is None or not self.initialised:
            self.time = now
            return
        dt = now - self.time
        self.time = now
        if dt <= 0:
            return
        x, y, vx, vy = self.state
        self.state = [x + vx * dt, y + vy * dt, vx, vy]
        f = [[1, 0, dt, 0], [0, 1, 0, dt], [0, 0, 1, 0], [0, 0, 0, 1]]
        p = _mul(_mul(f, self.cov), _transpose(f))
        q = self.q
        noise = [[q * dt ** 4 / 4, 0, q * dt ** 3 / 2, 0], [0, q * dt ** 4 / 4, 0, q * dt ** 3 / 2],
                 [q * dt ** 3 / 2, 0, q * dt ** 2, 0], [0, q * dt ** 3 / 2, 0, q * dt ** 2]]
        self.cov = [[p[i][j] + noise[i][j] for j in range(4)] for i in range(4)]

    def update(self, measured: tuple[float, float]) -> None:
        if not self.initialised:
            self.state = [measured[0], measured[1], 0.0, 0.0]
            self.cov = [[self.r if i == j and i < 2 else (1.0 if i == j else 0.0)
                         for j in range(4)] for i in range(4)]
            self.initialised = True
            return
        p = self.cov
        # H selects (x, y): S = P[:2,:2] + R, K = P[:, :2] S^-1
        s = [[p[0][0] + self.r, p[0][1]], [p[1][0], p[1][1] + self.r]]
        det = s[0][0] * s[1][1] - s[0][1] * s[1][0]
        s_inv = [[s[1][1] / det, -s[0][1] / det], [-s[1][0] / det, s[0][0] / det]]
        k = [[p[i][0] * s_inv[0][0] + p[i][1] * s_inv[1][0],
              p[i][0] * s_inv[0][1] + p[i][1] * s_inv[1][1]] for i in range(4)]
        innovation = [measured[0] - self.state[0], measured[1] - self.state[1]]
        self.state = [self.state[i] + k[i][0] * innovation[0] + k[i][1] * innovation[1] for i in range(4)]
        self.cov = [[p[i][j] - (k[i][0] * p[0][j] + k[i][1] * p[1][j]) for j in range(4)] for i in range(4)]


def _mul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(len(b))) for j in range(len(b[0]))] for i in range(len(a))]


def _transpose(a):
    return [list(row) for row in zip(*a)]
