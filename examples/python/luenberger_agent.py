"""The distributed Luenberger estimator (1.3) of the flagship, in numpy.

    zhat_i' = A_e zhat_i + K_i (y_i - C_e,i zhat_i) + sum_j a_ij L_ij (zhat_i - zhat_j)

on the augmented model z = [x; d]: A_e = [[A, B], [0, S]], C_e,i = [C_i D_i]
(channels stacked in order). The same sampled-data realisation as resbed's
C++ kind `luenberger` (agents/luenberger/): over [t_k, t_k + h) the last
delivered measurement and neighbour estimates are held, so one step is the
exact zero-order hold

    zhat_{k+1} = Phi zhat_k + Gamma [y_i; zhat_j1; ...],
    (Phi, Gamma) = ZOH of M = A_e - K_i C_e,i + sum_{j active} a_ij L_ij,
                          N = [K_i, -a_j1 L_ij1, ...],

with the terms never delivered left out (no innovation before the first
measurement; neighbour j is active once its first estimate arrived). The
agent transmits zhat_{k+1} to its out-neighbours every step.

params: K (n x m_i, required), L (n x n, or {"eye": n, "scale": c}),
        augmented (default true), z0 (default zeros).
"""

import numpy as np

import resbed


def _matrix(value):
    """A matrix param: nested lists, or {"eye": n, "scale": c}."""
    if isinstance(value, dict):
        return value.get("scale", 1.0) * np.eye(int(value["eye"]))
    return np.array(value, dtype=float)


def _model(plant, params):
    """(A_e, n_x, n): the estimator model of plant kind linear_exosystem."""
    if plant.model != "linear_exosystem":
        raise ValueError(f"needs plant model linear_exosystem, got {plant.model}")
    spec = plant.spec
    A = np.array(spec["A"], dtype=float)
    nx = A.shape[0]
    if not params.get("augmented", True):
        return A, nx, nx
    B = np.array(spec["B"], dtype=float).reshape(nx, -1)
    S = np.array(spec["S"], dtype=float).reshape(-1, B.shape[1]) if spec["S"] else np.zeros((0, 0))
    nd = max(S.shape[0], B.shape[1])
    Ae = np.zeros((nx + nd, nx + nd))
    Ae[:nx, :nx] = A
    Ae[:nx, nx:] = B
    Ae[nx:, nx:] = S
    return Ae, nx, nx + nd


class LuenbergerAgent:
    @staticmethod
    def recorded(plant, params):
        _, _, n = _model(plant, params)
        return [f"zhat{i + 1}" for i in range(n)]

    def __init__(self, setup, params):
        self.A, nx, self.n = _model(setup.plant, params)
        sensor = next(s for s in setup.plant.spec["sensors"] if s["agent"] == setup.id)
        rows = []
        for channel in sensor["channels"]:
            C = np.array(channel["C"], dtype=float)
            D = np.array(channel["D"], dtype=float).reshape(C.shape[0], -1)
            rows.append(np.hstack([C, D]) if self.n > nx else C)
        self.C = np.vstack(rows)
        self.K = _matrix(params["K"])
        L = _matrix(params["L"])
        if self.K.shape != (self.n, self.C.shape[0]):
            raise ValueError(f"K is {self.K.shape}, expected {(self.n, self.C.shape[0])}")
        if L.shape != (self.n, self.n):
            raise ValueError(f"L is {L.shape}, expected {(self.n, self.n)}")
        self.h = setup.step
        self.neighbours = sorted(setup.neighbours.items())  # [(j, a_ij)], ascending j
        self.L = {j: L for j, _ in self.neighbours}
        self.z = np.zeros(self.n) + np.array(params.get("z0", 0.0), dtype=float)
        self.cache = {}  # (Phi, Gamma) per active set

    def _discretisation(self, key):
        if key not in self.cache:
            measured, active = key
            M = self.A.copy()
            blocks = []
            if measured:
                M -= self.K @ self.C
                blocks.append(self.K)
            for (j, a), on in zip(self.neighbours, active):
                if on:
                    M += a * self.L[j]
                    blocks.append(-a * self.L[j])
            N = np.hstack(blocks) if blocks else np.zeros((self.n, 0))
            self.cache[key] = resbed.zoh(M, N, self.h)
        return self.cache[key]

    def step(self, inputs):
        y, received = inputs.measurement, inputs.neighbours
        key = (y is not None, tuple(j in received for j, _ in self.neighbours))
        Phi, Gamma = self._discretisation(key)
        held = ([y] if y is not None else []) + [received[j] for j, _ in self.neighbours if j in received]
        record = self.z
        self.z = Phi @ self.z + (Gamma @ np.concatenate(held) if held else 0.0)
        return {"record": record, "message": self.z}
