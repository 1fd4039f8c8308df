#!/usr/bin/env python3
"""The paper's balancing as a user would script it in NumPy/SciPy, to time against equibal-bench.

Vectorised over the 361 states with closed-form in-line slider-crank kinematics, two ways, both L-BFGS-B from
z0 (one start):
  tuned: the shaking screw written linear in each link's inertial parameters, Eq. 8 with its exact gradient;
  plain: Newton-Euler on whole links at every evaluation, gradient by SciPy's finite differences.
Run: python3 src/bench/scipy_baseline.py   (Debian: apt-get install python3-numpy python3-scipy)
"""
import statistics
import time

import numpy as np
from scipy.optimize import minimize

L1, L2 = 0.25, 0.4
M1, M2, M3 = 1.64346901, 2.51946901, 0.0
OMEGA = 500 * 2 * np.pi / 60
NU = 0.5
Z0 = np.array([0.082151536086865, 0.125, 0.0, 0.125142514390283, 0.2, 0.0])
LOWER = [0, -0.25, -0.25, 0, -0.4, -0.4]
UPPER = [0.780044250948621, 0.25, 0.25, 0.630007166350541, 0.4, 0.4]


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def rot90(v):
    return np.stack([-v[..., 1], v[..., 0]], axis=-1)


def solve(plain=False):
    phi = np.deg2rad(np.arange(361.0))
    B = L1 * np.stack([np.cos(phi), np.sin(phi)], axis=-1)
    dB = OMEGA * rot90(B)
    ddB = -OMEGA**2 * B
    xc = L1 * np.cos(phi) + np.sqrt(L2**2 - (L1 * np.sin(phi)) ** 2)
    C = np.stack([xc, np.zeros_like(xc)], axis=-1)
    d = C - B
    dCx = np.einsum("ij,ij->i", d, dB) / d[:, 0]
    dd = np.stack([dCx, np.zeros_like(dCx)], axis=-1) - dB
    ddCx = (np.einsum("ij,ij->i", d, ddB) - np.einsum("ij,ij->i", dd, dd)) / d[:, 0]
    ddC = np.stack([ddCx, np.zeros_like(ddCx)], axis=-1)
    add = ddC - ddB
    # shaking = Y pi + y0 per state, pi = (m1 x1, m1 y1, m1 k1, m2 x2, m2 y2, m2 k2), k = r^2 + x^2 + y^2
    n = len(phi)
    Y = np.zeros((n, 3, 6))
    e = B / L1
    for k, a in enumerate([e, rot90(e)]):  # crank: G1 = x e + y S e, a_G1 = -w^2 G1
        acc = -OMEGA**2 * a
        Y[:, 0, k] = -cross(a, acc)
        Y[:, 1:, k] = -acc
    for k, (a, acc) in enumerate([(d, add), (rot90(d), rot90(add))]):
        Y[:, 0, 3 + k] = -(cross(B, acc / L2) + cross(a / L2, ddB))
        Y[:, 1:, 3 + k] = -acc / L2
    Y[:, 0, 5] = -cross(d, add) / L2**2
    y0 = np.zeros((n, 3))
    y0[:, 0] = -M2 * cross(B, ddB) - M3 * cross(C, ddC)
    y0[:, 1:] = -(M2 * ddB + M3 * ddC)
    x = np.linalg.norm(C, axis=1)
    M = M1 + M2 + M3
    w = np.stack([NU / (M * x**2 * OMEGA**2) ** 2, (1 - NU) / (M * x * OMEGA**2) ** 2,
                  (1 - NU) / (M * x * OMEGA**2) ** 2], axis=-1)

    def f(z):
        r1, x1, y1, r2, x2, y2 = z
        pi = np.array([M1 * x1, M1 * y1, M1 * (r1**2 + x1**2 + y1**2), M2 * x2, M2 * y2, M2 * (r2**2 + x2**2 + y2**2)])
        s = Y @ pi + y0
        value = np.sum(w * s**2)
        dpi = 2 * np.einsum("ij,ijk->k", w * s, Y)
        J = np.zeros((6, 6))
        for b, m in ((0, M1), (3, M2)):
            r, xx, yy = z[b : b + 3]
            J[b : b + 3, b : b + 3] = [[0, m, 0], [0, 0, m], [2 * m * r, 2 * m * xx, 2 * m * yy]]
        return value, J.T @ dpi

    def f_plain(z):
        r1, x1, y1, r2, x2, y2 = z
        G1 = x1 * e + y1 * rot90(e)
        aG1 = -OMEGA**2 * G1
        e2 = d / L2
        G2 = B + x2 * e2 + y2 * rot90(e2)
        aG2 = ddB + (x2 * add + y2 * rot90(add)) / L2
        alpha2 = cross(d, add) / L2**2
        F = -(M1 * aG1 + M2 * aG2 + M3 * ddC)
        tau = -(M1 * cross(G1, aG1) + M2 * cross(G2, aG2) + M2 * r2**2 * alpha2)
        return np.sum((1 - NU) * (np.hypot(F[:, 0], F[:, 1]) / (M * x * OMEGA**2)) ** 2
                      + NU * (tau / (M * x**2 * OMEGA**2)) ** 2)

    bounds = list(zip(LOWER, UPPER))
    if plain:
        return minimize(f_plain, Z0, method="L-BFGS-B", bounds=bounds)
    return minimize(f, Z0, jac=True, method="L-BFGS-B", bounds=bounds, options=dict(ftol=1e-15, gtol=1e-12))


if __name__ == "__main__":
    for plain in (False, True):
        result = solve(plain)
        times = []
        for _ in range(100):
            t = time.perf_counter()
            solve(plain)
            times.append(time.perf_counter() - t)
        label = "plain (Newton-Euler each call, finite-difference gradient)" if plain else "tuned (regressor, exact gradient)"
        print(f"{label}: objective {result.fun:.6f}, {result.nfev} evaluations, "
              f"median {statistics.median(times) * 1e3:.2f} ms over {len(times)} runs")
