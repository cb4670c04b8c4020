#!/usr/bin/env python3
"""NumPy reference implementation of the ductus-mpc LQT benchmark.

This is the NumPy baseline that docs/performance.md compares ductus-mpc
against. It solves the same reference problem as `ductus bench`, using
plain, idiomatic NumPy and nothing else.

Reference problem (order n, D = 2, N steps, dt = 0.01):
  * State xi = [x, x', ..., x^(n-1)] in blocks of D = 2, position block
    first. The control u in R^2 is the n-th derivative. A and B are the exact
    zero-order-hold discretisation of a chain of n integrators, written as
    kron(A1, I2) and kron(B1, I2).
  * Four targets mu_i = (i, i mod 2), Sigma_i = 0.01 I. Step t follows target
    floor(4 t / N): Q_t = Sigma^-1 on the position block, 0 on derivatives,
    reference xihat_t = [mu, 0, ...]. At t = N-1 every derivative component
    also gets weight 1e6 (reference 0), so the motion ends at rest.
  * R = 1e-6 I for the N-1 controls; xi_0 = 0.
  * J = sum_t (xihat_t - xi_t)^T Q_t (xihat_t - xi_t) + sum_t u_t^T R u_t.

Solvers:
  iterative  backward Riccati recursion with an affine term, then a forward
             rollout (O(N) work).
  batch      the dense least-squares form (eq. 13-16 of the paper): build
             S_xi, S_u and block-diagonal Q and R, form
             H = S_u^T Q S_u + R, factor it with np.linalg.cholesky (the
             factor that a "batch with distribution" caller needs for the
             covariance) and solve for u with that factor.

Every timed call begins with the per-step Q_t, xihat_t arrays and ends with the
whole state trajectory. Each result line is one JSON object:
  {"impl": "numpy", "case": ..., "order": n, "steps": N, "median_us": ...,
   "end": [x, y]}
Lines that start with '#' are comments (sanity checks, skipped cases).

For a one-core comparison, run with OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1.
"""

import argparse
import json
import math
import time

import numpy as np

D = 2
DT = 0.01
BATCH_MAX_STEPS = 800


def build_problem(n, steps, dt=DT):
    """Return A, B, per-step Q (steps, nx, nx), xihat (steps, nx), R."""
    a1 = np.zeros((n, n))
    for i in range(n):
        for j in range(i, n):
            a1[i, j] = dt ** (j - i) / math.factorial(j - i)
    b1 = np.array([dt ** (n - i) / math.factorial(n - i) for i in range(n)])
    A = np.kron(a1, np.eye(D))
    B = np.kron(b1.reshape(n, 1), np.eye(D))

    nx = n * D
    mus = [np.array([i, i % 2], dtype=float) for i in range(4)]
    prec = np.linalg.inv(0.01 * np.eye(D))  # Sigma^-1 = 100 I
    Q = np.zeros((steps, nx, nx))
    xihat = np.zeros((steps, nx))
    for t in range(steps):
        Q[t, :D, :D] = prec
        xihat[t, :D] = mus[4 * t // steps]
    Q[-1, D:, D:] += 1e6 * np.eye(nx - D)
    R = 1e-6 * np.eye(D)
    return A, B, Q, xihat, R


def solve_iterative(A, B, Q, xihat, R, xi0):
    """Backward Riccati recursion with affine term, then forward rollout."""
    steps, nx = xihat.shape
    K = np.zeros((steps - 1, D, nx))
    k = np.zeros((steps - 1, D))
    P = Q[-1].copy()
    p = Q[-1] @ xihat[-1]
    for t in range(steps - 2, -1, -1):
        BtP = B.T @ P
        S = R + BtP @ B
        Btp = B.T @ p
        K[t] = np.linalg.solve(S, BtP @ A)
        k[t] = np.linalg.solve(S, Btp)
        P = Q[t] + A.T @ P @ A - K[t].T @ S @ K[t]
        P = 0.5 * (P + P.T)
        p = Q[t] @ xihat[t] + A.T @ p - K[t].T @ Btp

    xi = np.zeros((steps, nx))
    u = np.zeros((steps - 1, D))
    xi[0] = xi0
    for t in range(steps - 1):
        u[t] = k[t] - K[t] @ xi[t]
        xi[t + 1] = A @ xi[t] + B @ u[t]
    return xi, u


def solve_batch(A, B, Q, xihat, R, xi0):
    """Dense batch solution; H is factored by Cholesky and used for the solve."""
    steps, nx = xihat.shape
    nu = B.shape[1]
    powers = [np.eye(nx)]
    for _ in range(steps - 1):
        powers.append(A @ powers[-1])
    S_xi = np.vstack(powers)  # (steps*nx, nx)
    AkB = [Ak @ B for Ak in powers]
    S_u = np.zeros((steps * nx, (steps - 1) * nu))
    for t in range(1, steps):
        for j in range(t):
            S_u[t * nx:(t + 1) * nx, j * nu:(j + 1) * nu] = AkB[t - 1 - j]
    Qbig = np.zeros((steps * nx, steps * nx))
    for t in range(steps):
        Qbig[t * nx:(t + 1) * nx, t * nx:(t + 1) * nx] = Q[t]
    Rbig = np.kron(np.eye(steps - 1), R)

    SuT_Q = S_u.T @ Qbig
    H = SuT_Q @ S_u + Rbig
    g = SuT_Q @ (xihat.reshape(-1) - S_xi @ xi0)
    L = np.linalg.cholesky(H)  # H = L L^T; L^-T is the covariance factor
    u = np.linalg.solve(L.T, np.linalg.solve(L, g))
    xi = S_xi @ xi0 + S_u @ u
    return xi.reshape(steps, nx), u.reshape(steps - 1, nu)


def cost(xi, u, Q, xihat, R):
    e = xihat - xi
    return float(np.einsum("ti,tij,tj->", e, Q, e) + np.einsum("ti,ij,tj->", u, R, u))


def time_solver(fn, args, repeat):
    """Median wall time in microseconds. repeat=None: auto (>= 3, ~0.5 s total)."""
    t0 = time.perf_counter()
    result = fn(*args)  # warm-up, also gives the result
    first = time.perf_counter() - t0
    if repeat is None:
        repeat = max(3, math.ceil(0.5 / max(first, 1e-9)))
    samples = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(*args)
        samples.append(time.perf_counter() - t0)
    return float(np.median(samples)) * 1e6, result


def int_list(text):
    return [int(v) for v in text.split(",") if v.strip()]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orders", type=int_list, default=[2, 3, 4, 5, 6],
                    help="comma-separated system orders (default 2,3,4,5,6)")
    ap.add_argument("--steps", type=int_list, default=[200],
                    help="comma-separated horizon lengths N (default 200)")
    ap.add_argument("--repeat", type=int, default=None,
                    help="timed repetitions (default: auto, >= 3 and ~0.5 s)")
    args = ap.parse_args()

    print(f"# numpy {np.__version__}")
    for steps in args.steps:
        for n in args.orders:
            A, B, Q, xihat, R = build_problem(n, steps)
            xi0 = np.zeros(n * D)
            problem = (A, B, Q, xihat, R, xi0)

            us, (xi_it, u_it) = time_solver(solve_iterative, problem, args.repeat)
            end_it = xi_it[-1, :D]
            print(json.dumps({"impl": "numpy", "case": "iterative", "order": n,
                              "steps": steps, "median_us": round(us, 1),
                              "end": end_it.tolist()}), flush=True)

            if steps > BATCH_MAX_STEPS:
                print(f"# order {n}, steps {steps}: batch skipped "
                      f"(steps > {BATCH_MAX_STEPS}: dense matrices too slow/large)",
                      flush=True)
                continue
            us, (xi_b, u_b) = time_solver(solve_batch, problem, args.repeat)
            end_b = xi_b[-1, :D]
            print(json.dumps({"impl": "numpy", "case": "batch", "order": n,
                              "steps": steps, "median_us": round(us, 1),
                              "end": end_b.tolist()}), flush=True)

            j_it = cost(xi_it, u_it, Q, xihat, R)
            j_b = cost(xi_b, u_b, Q, xihat, R)
            print(f"# sanity order {n}, steps {steps}: "
                  f"end iterative ({end_it[0]:.9f}, {end_it[1]:.9f}) "
                  f"batch ({end_b[0]:.9f}, {end_b[1]:.9f}) "
                  f"max|diff end| {np.max(np.abs(end_it - end_b)):.2e} "
                  f"max|diff traj| {np.max(np.abs(xi_it - xi_b)):.2e} "
                  f"J iterative {j_it:.9g} batch {j_b:.9g}", flush=True)


if __name__ == "__main__":
    main()
