#!/usr/bin/env python3
"""A vectorised numpy implementation of the tracer's Maxwellian HCS theory, to time
`roughgas.sweep` against (issue 23), and an independent check of its numbers.

The theory, from derivations/production-rates.md and impurity-hcs.md, written afresh here
with arrays over the sweep's points (no code of the crate):
  * rates (3.12)-(3.13): xi^tr T^tr = K v (c.T), xi^rot T^rot = K v (d.T), T = (T_i^tr,
    T_j^tr, T_i^rot, T_j^rot), c = (2(1+a+eta) - q M_j, -q M_i, -eta^2 M_j/k_i,
    -eta^2 M_i/k_j), d = (-eta^2 M_j, -eta^2 M_i, 2 eta - eta^2 M_j/k_i, -eta^2 M_i/k_j)/k_i,
    q = (1+a)^2 + eta^2, eta = (1+b)/(1 + M_j/k_i + M_i/k_j) (3.4), K = 4(2 pi)^(1/2)/3
    n_j sigma_ij^2 M_j;
  * host (4.2): (c2+c3) theta^2 + (c0+c1-d2-d3) theta - (d0+d1) = 0, the positive root;
    zeta = K v (c.T) at T = (1, 1, theta, theta), v = 2^(1/2);
  * impurity (impurity-hcs.md 2.2-2.7): x = (1 + tau_tr/mu)^(1/2), E1 = L1 + R1 y, E2 = L2 +
    R2 y, Q = L1 R2 - L2 R1 a quartic in x, its roots by batched companion-matrix
    eigenvalues; the physical root: real, x > 1, tau_rot = -L1/R1 > 0 and linearly stable
    (tr J < 0, det J > 0 with J of eq. 3.3).

Usage: python3 benches/sweep_numpy_reference.py [--points N] [--repeat R] [--only roughgas|numpy]
Times both (side by side, alternated, the median of R runs each) for the equal-density sweep
sigma1/sigma2 in [0.5, 4], m1/m2 = (sigma1/sigma2)^3 at the seed scene's alpha = 0.9,
beta = -0.5, kappa = 0.4, and checks that they agree (relative 1e-9; the crate polishes its
roots on the balance equations, the eigenvalues here are good to about 1e-12).

Both run in this one process under the same conditions. Before the timed runs each is called
once, untimed, on 1,000 points, and the script then waits 0.2 s (since 2026-12-24,
impurity-hcs.md §8.24): importing numpy starts OpenBLAS's worker threads, which spin for
about 0.1 s (perf: ~40 ms of CPU in `blas_thread_server` right after the import, none later:
the reference's batched 4x4 eigenproblems and elementwise algebra never wake them) on the
cores the first timed run uses, whichever implementation that is. Without the pause only the
first of the R runs is affected (the medians move by less than the machine's noise).
"""

import argparse
import math
import statistics
import time

import numpy as np


def forms(alpha, beta, k_i, k_j, m_i, m_j):
    """The linear forms c, d of (3.12)-(3.13) (arrays over points), and M_i, M_j."""
    M_i = m_i / (m_i + m_j)
    M_j = m_j / (m_i + m_j)
    eta = (1 + beta) / (1 + M_j / k_i + M_i / k_j)
    q = (1 + alpha) ** 2 + eta**2
    e2 = eta**2
    c = (2 * (1 + alpha + eta) - q * M_j, -q * M_i, -e2 * M_j / k_i, -e2 * M_i / k_j)
    d = tuple(t / k_i for t in (-e2 * M_j, -e2 * M_i, 2 * eta - e2 * M_j / k_i, -e2 * M_i / k_j))
    return c, d, M_i, M_j


def host(alpha22, beta22, kappa2):
    """theta = T2rot/T2tr and zeta (units n2 sigma2^2 sqrt(T2tr/m2)) of the host, eq. (4.2)."""
    c, d, _, M_j = forms(alpha22, beta22, kappa2, kappa2, 1.0, 1.0)
    a2, a1, a0 = c[2] + c[3], c[0] + c[1] - d[2] - d[3], -(d[0] + d[1])
    theta = (-a1 - np.sqrt(a1 * a1 - 4 * a2 * a0)) / (2 * a2)  # a2 < 0: the positive root
    K = 4 * math.sqrt(2 * math.pi) / 3 * M_j
    zeta = K * math.sqrt(2.0) * (c[0] + c[1] + (c[2] + c[3]) * theta)
    return theta, zeta


def impurity(alpha12, beta12, kappa1, kappa2, mu, size, theta, zeta):
    """tau_tr, tau_rot of the physical root (NaN where none), arrays over points."""
    c, d, _, M_j = forms(alpha12, beta12, kappa1, kappa2, mu, 1.0)
    s12 = 0.5 * (size + 1.0)
    K = 4 * math.sqrt(2 * math.pi) / 3 * s12**2 * M_j
    n = mu.shape[0]
    # polynomials in x as coefficient arrays [x^0, x^1, x^2, x^3] over points
    # T1tr = mu (x^2 - 1): (-mu, 0, mu); L1 = K x (c0 T1tr + c1 + c3 theta) - zeta T1tr
    z = np.zeros(n)
    L1 = np.stack([zeta * mu, K * (c[1] + c[3] * theta - c[0] * mu), -zeta * mu, K * c[0] * mu])
    R1 = np.stack([z, K * c[2] * theta, z, z])
    L2 = np.stack([z, K * (d[1] + d[3] * theta - d[0] * mu), z, K * d[0] * mu])
    R2 = np.stack([-zeta * theta, K * d[2] * theta, z, z])

    def mul(a, b):
        out = np.zeros((7, n))
        for i in range(4):
            for j in range(4):
                out[i + j] += a[i] * b[j]
        return out

    Q = mul(L1, R2) - mul(L2, R1)  # degree 4
    lead = Q[4]
    comp = np.zeros((n, 4, 4))
    comp[:, 1:, :3] = np.eye(3)
    comp[:, :, 3] = -(Q[:4] / lead).T
    roots = np.linalg.eigvals(comp)  # (n, 4)
    x = roots.real
    real = np.abs(roots.imag) <= 1e-9 * np.maximum(1.0, np.abs(x))
    powers = np.stack([np.ones_like(x), x, x * x, x * x * x])  # (4, n, 4)

    def ev(p):
        return np.einsum("kn,knr->nr", p, powers)

    l1, r1 = ev(L1), ev(R1)
    tau_tr = mu[:, None] * (x * x - 1)
    tau_rot = -l1 / r1
    # stability (impurity-hcs.md eq. 3.3): J at each root, with T = (tau_tr, 1, theta tau_rot, theta)
    th, m = theta[:, None], mu[:, None]
    St = c[0][:, None] * tau_tr + c[1][:, None] + c[2][:, None] * th * tau_rot + c[3][:, None] * th
    Sr = d[0][:, None] * tau_tr + d[1][:, None] + d[2][:, None] * th * tau_rot + d[3][:, None] * th
    Kx = K[:, None] * x
    J11 = -K[:, None] * (St / (2 * m * x) + x * c[0][:, None] - x * St / tau_tr)
    J12 = -Kx * c[2][:, None] * th * tau_rot / tau_tr
    J21 = -K[:, None] * (tau_tr * Sr / (2 * m * x * th * tau_rot) + x * d[0][:, None] * tau_tr / (th * tau_rot))
    J22 = -Kx * (d[2][:, None] - Sr / (th * tau_rot))
    with np.errstate(invalid="ignore"):
        ok = real & (x > 1) & (tau_rot > 0) & (J11 + J22 < 0) & (J11 * J22 - J12 * J21 > 0)
    pick = np.argmax(ok, axis=1)
    has = ok[np.arange(n), pick]
    out_tr = np.where(has, tau_tr[np.arange(n), pick], np.nan)
    out_rot = np.where(has, tau_rot[np.arange(n), pick], np.nan)
    return out_tr, out_rot


def sweep_equal_density(start, stop, points, alpha=0.9, beta=-0.5, kappa=0.4):
    """The columns of `roughgas sweep --vary size-ratio --mass-law equal-density`."""
    size = np.linspace(start, stop, points)
    mu = size**3
    theta, zeta = host(alpha, beta, kappa)
    ones = np.ones(points)
    tau_tr, tau_rot = impurity(alpha * ones, beta * ones, kappa * ones, kappa * ones, mu, size,
                               theta * ones, zeta * ones)
    return {"size_ratio": size, "mass_ratio": mu, "theta": theta * ones, "zeta": zeta * ones,
            "tau_tr": tau_tr, "tau_rot": tau_rot}


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=1_000_000)
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--only", choices=["roughgas", "numpy"],
                    help="run one of the two once (for timing whole processes side by side)")
    a = ap.parse_args()
    import roughgas

    if a.only:
        if a.only == "roughgas":
            roughgas.sweep(vary="size_ratio", start=0.5, stop=4.0, points=a.points, mass_law="equal_density")
        else:
            sweep_equal_density(0.5, 4.0, a.points)
        return

    # untimed warm-up of both, then let OpenBLAS's start-up spin end (see the docstring)
    roughgas.sweep(vary="size_ratio", start=0.5, stop=4.0, points=1000, mass_law="equal_density")
    sweep_equal_density(0.5, 4.0, 1000)
    time.sleep(0.2)
    times = {"roughgas.sweep": [], "numpy reference": []}
    for _ in range(a.repeat):
        t = time.perf_counter()
        r = roughgas.sweep(vary="size_ratio", start=0.5, stop=4.0, points=a.points, mass_law="equal_density")
        times["roughgas.sweep"].append(time.perf_counter() - t)
        t = time.perf_counter()
        ref = sweep_equal_density(0.5, 4.0, a.points)
        times["numpy reference"].append(time.perf_counter() - t)
    for k in ["tau_tr", "tau_rot", "theta", "zeta"]:
        both = ~np.isnan(r[k]) & ~np.isnan(ref[k])
        rel = np.max(np.abs(r[k][both] - ref[k][both]) / np.abs(r[k][both]))
        assert (np.isnan(r[k]) == np.isnan(ref[k])).all(), f"{k}: the two disagree on where the HCS exists"
        assert rel < 1e-9, f"{k}: relative difference {rel:.3g}"
        print(f"{k:8s} agree: max relative difference {rel:.2g}")
    for k, v in times.items():
        print(f"{k:16s} {a.points} points: median {statistics.median(v):.3f} s  (min {min(v):.3f}, max {max(v):.3f})")
    ratios = [n / s for n, s in zip(times["numpy reference"], times["roughgas.sweep"])]
    print(f"numpy reference / roughgas.sweep: median {statistics.median(ratios):.2f} (min {min(ratios):.2f}, max {max(ratios):.2f})")


if __name__ == "__main__":
    main()
