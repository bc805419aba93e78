#!/usr/bin/python3
"""Estimator gains of the flagship scenario: the four-DEG grid of thesis
section 4.6 with the distributed estimator (1.3) on the augmented model.

Run with the system interpreter (needs numpy only):
    /usr/bin/python3 tools/design_flagship_gains.py [--h 1e-3] [--c 6] [--alpha 1.0] [--q 1.0]

Model (section 4.6): x' = A x + B d, d' = S d + gamma, y_i = C_i x + D_i d,
B = I4, D_i = (printed 4x2 matrix)^T (2x4, same for every agent), C_i picks
coordinates (i, i+1 mod 4), ring Laplacian. Estimator model z = [x; d]:
    A_e = [[A, B], [0, S]],   C_e,i = [C_i, D_i]   (n = 8, m_i = 2).
Estimator (1.3), signs as printed:
    zhat_i' = A_e zhat_i + K_i (y_i - C_e,i zhat_i) + sum_j a_ij L (zhat_i - zhat_j),
with a common L = -c I8 (consensus).

Design. With R = I, Q = q I, P > 0 solves the CARE of the shifted pair
(A_e + alpha I, C) where C = col(C_e,1..C_e,N):
    (A_e + alpha I) P + P (A_e + alpha I)^T - P C^T C P + Q = 0,
so A_e - P C^T C has every eigenvalue left of -alpha. Distributed gains
K_i = N P C_e,i^T make the network average of the innovations equal to the
centralised Kalman-Bucy correction: (1/N) sum_i K_i C_e,i = P C^T C. The
consensus gain c makes the disagreement modes fast enough (ring: lambda_2 = 2).

Verification (printed):
  * continuous global error matrix
        A_cl = I_N (x) A_e - blkdiag(K_i C_e,i) + Lap (x) L
    (Lap (x) L gives sum_j a_ij L (e_i - e_j), the sign of (1.3));
  * sampled-data error matrix at step h with y_i and zhat_j held over
    [t_k, t_k + h) (exactly what LuenbergerEstimator::step() does):
        e_{i,k+1} = Phi_i e_{i,k} + sum_j Gamma_ij e_{j,k} + (bias terms in z_k)
        M_i = A_e - K_i C_e,i + deg_i L,  Phi_i = e^{M_i h},
        Gamma_ij = int_0^h e^{M_i s} ds (-a_ij L);
    its spectral radius, and the same with neighbour estimates delayed by one
    step (robustness to a lockstep that delivers zhat_j(t_{k-1})).
"""
import argparse
import math
import sys

import numpy as np

# ---- section 4.6 ----------------------------------------------------------
A = np.array([[-0.837, 0.5427, 0, 0],
              [-0.5427, -0.837, 0, 0],
              [0, 0, -0.9851, 0],
              [0, 0, 0, -0.9556]])
B = np.eye(4)
D_printed = np.array([[0.24, 0.22],
                      [0.42, 0.40],
                      [0.16, 0.16],
                      [0.18, 0.16]])
D = D_printed.T  # 2x4
S = np.array([[1.5, 0, -3, 0],
              [0, -1.5, 0, 3],
              [3, 0, -1.5, 0],
              [-3, 0, 1.5, 0]])
LAP = np.array([[2, -1, 0, -1],
                [-1, 2, -1, 0],
                [0, -1, 2, -1],
                [-1, 0, -1, 2]], dtype=float)
N = 4
NX, ND = 4, 4
n = NX + ND


def C_of(i):  # agent i = 1..4 measures coordinates i and i+1 (mod 4)
    C = np.zeros((2, NX))
    C[0, i - 1] = 1.0
    C[1, i % NX] = 1.0
    return C


Ae = np.block([[A, B], [np.zeros((ND, NX)), S]])
Ce = [np.hstack([C_of(i), D]) for i in range(1, N + 1)]
ADJ = -LAP + np.diag(np.diag(LAP))


# ---- numerics (numpy only) -------------------------------------------------
def expm(M):
    """Matrix exponential: scaling and squaring with a degree-18 Taylor series
    (||M / 2^s|| <= 1/4, truncation below 1e-20 relative)."""
    norm = np.linalg.norm(M, 1)
    s = max(0, int(math.ceil(math.log2(norm / 0.25)))) if norm > 0.25 else 0
    X = M / (2.0 ** s)
    E = np.eye(M.shape[0])
    term = np.eye(M.shape[0])
    for k in range(1, 19):
        term = term @ X / k
        E = E + term
    for _ in range(s):
        E = E @ E
    return E


def care(A_, G, Q):
    """Stabilising P of A_ P + P A_^T - P G P + Q = 0 (filter form, G = C^T C)
    from the stable invariant subspace of the Hamiltonian."""
    m = A_.shape[0]
    H = np.block([[A_, -G], [-Q, -A_.T]])  # for the dual (control) form with A_^T
    # Control-form CARE for (A_^T, C^T): A_ P + P A_^T - P G P + Q = 0 is
    # X A + A^T X - X G X + Q = 0 with A -> A_^T.
    H = np.block([[A_.T, -G], [-Q, -A_]])
    w, V = np.linalg.eig(H)
    stable = V[:, w.real < 0]
    if stable.shape[1] != m:
        raise RuntimeError("CARE: Hamiltonian has eigenvalues on the imaginary axis")
    X1, X2 = stable[:m, :], stable[m:, :]
    P = np.real(X2 @ np.linalg.inv(X1))
    P = 0.5 * (P + P.T)
    res = A_ @ P + P @ A_.T - P @ G @ P + Q
    if np.linalg.norm(res) > 1e-8 * max(1.0, np.linalg.norm(P)):
        raise RuntimeError("CARE residual too large: %g" % np.linalg.norm(res))
    return P


def zoh(M, Nm, h):
    """Phi = e^{M h}, Gamma = int_0^h e^{M s} ds Nm via the block exponential."""
    k, m = M.shape[0], Nm.shape[1]
    blk = np.zeros((k + m, k + m))
    blk[:k, :k] = M * h
    blk[:k, k:] = Nm * h
    E = expm(blk)
    return E[:k, :k], E[:k, k:]


def design(alpha, q, c):
    Cs = np.vstack(Ce)
    P = care(Ae + alpha * np.eye(n), Cs.T @ Cs, q * np.eye(n))
    # Rounded to the 6 significant digits printed, so that the checks below
    # verify exactly the gains that go into the scenario.
    K = [np.vectorize(lambda v: float("%.6g" % v))(N * P @ Ce[i].T) for i in range(N)]
    L = -c * np.eye(n)
    return P, K, L


def global_continuous(K, L):
    Acl = np.kron(np.eye(N), Ae) + np.kron(LAP, L)
    for i in range(N):
        Acl[i * n:(i + 1) * n, i * n:(i + 1) * n] -= K[i] @ Ce[i]
    return Acl


def global_sampled(K, L, h):
    """Homogeneous part of the sampled error map, and the norm of the bias
    map z_k -> e_{k+1} (zero for an exact discretisation)."""
    G = np.zeros((N * n, N * n))
    bias = np.zeros((N * n, n))
    Phi_true = expm(Ae * h)
    for i in range(N):
        nbrs = [j for j in range(N) if ADJ[i, j] > 0]
        M = Ae - K[i] @ Ce[i] + sum(ADJ[i, j] * L for j in nbrs)
        Nm = np.hstack([K[i]] + [-ADJ[i, j] * L for j in nbrs])
        Phi, Gam = zoh(M, Nm, h)
        G[i * n:(i + 1) * n, i * n:(i + 1) * n] = Phi
        b = Phi + Gam[:, :2] @ Ce[i] - Phi_true
        for p, j in enumerate(nbrs):
            blk = Gam[:, 2 + p * n: 2 + (p + 1) * n]
            G[i * n:(i + 1) * n, j * n:(j + 1) * n] += blk
            b = b + blk
        bias[i * n:(i + 1) * n, :] = b
    return G, bias


def global_sampled_delayed(K, L, h):
    """Neighbour estimates one step old: state [e_k; e_{k-1}]."""
    G0 = np.zeros((N * n, N * n))
    G1 = np.zeros((N * n, N * n))
    for i in range(N):
        nbrs = [j for j in range(N) if ADJ[i, j] > 0]
        M = Ae - K[i] @ Ce[i] + sum(ADJ[i, j] * L for j in nbrs)
        Nm = np.hstack([K[i]] + [-ADJ[i, j] * L for j in nbrs])
        Phi, Gam = zoh(M, Nm, h)
        G0[i * n:(i + 1) * n, i * n:(i + 1) * n] = Phi
        for p, j in enumerate(nbrs):
            G1[i * n:(i + 1) * n, j * n:(j + 1) * n] = Gam[:, 2 + p * n: 2 + (p + 1) * n]
    Z = np.zeros_like(G0)
    return np.block([[G0, G1], [np.eye(N * n), Z]])


def simulate(K, L, h, T=30.0):
    """Noise-free sampled-data run with the exact per-step maps: plant from the
    section 4.6 initial values (x = 5, d = 0.3), estimates from 0. Returns the
    times and ||col(zhat_i - z)|| / sqrt(N) at every second."""
    Phi_true = expm(Ae * h)
    maps = []
    for i in range(N):
        nbrs = [j for j in range(N) if ADJ[i, j] > 0]
        M = Ae - K[i] @ Ce[i] + sum(ADJ[i, j] * L for j in nbrs)
        Nm = np.hstack([K[i]] + [-ADJ[i, j] * L for j in nbrs])
        maps.append((nbrs,) + zoh(M, Nm, h))
    z = np.concatenate([5.0 * np.ones(NX), 0.3 * np.ones(ND)])
    zh = [np.zeros(n) for _ in range(N)]
    steps = int(round(T / h))
    every = int(round(1.0 / h))
    out = []
    for k in range(steps + 1):
        if k % every == 0:
            e = np.concatenate([zh[i] - z for i in range(N)])
            out.append((k * h, np.linalg.norm(e) / math.sqrt(N), np.linalg.norm(z)))
        new = []
        for i in range(N):
            nbrs, Phi, Gam = maps[i]
            u = np.concatenate([Ce[i] @ z] + [zh[j] for j in nbrs])
            new.append(Phi @ zh[i] + Gam @ u)
        zh = new
        z = Phi_true @ z
    return out


def yaml_matrix(M, indent):
    pad = " " * indent
    rows = ["[" + ", ".join("%.6g" % (v + 0.0) for v in row) + "]" for row in M]
    return "\n".join(pad + "- " + r for r in rows)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--h", type=float, default=1e-3, help="sample period [s]")
    ap.add_argument("--alpha", type=float, default=1.0, help="CARE shift (decay rate of the average)")
    ap.add_argument("--q", type=float, default=1.0, help="CARE state weight Q = q I")
    ap.add_argument("--c", type=float, default=6.0, help="consensus gain, L = -c I")
    args = ap.parse_args()

    print("# eig(S) =", np.array2string(np.linalg.eigvals(S), precision=4))
    print("# eig(A_e) =", np.array2string(np.linalg.eigvals(Ae), precision=4))
    for i in range(N):  # local (A_e, C_e,i) observability
        O = np.vstack([Ce[i] @ np.linalg.matrix_power(Ae, k) for k in range(n)])
        print("# rank of the observability matrix of (A_e, C_e,%d) = %d of %d"
              % (i + 1, np.linalg.matrix_rank(O), n))
    Cs = np.vstack(Ce)
    O = np.vstack([Cs @ np.linalg.matrix_power(Ae, k) for k in range(n)])
    print("# rank of the observability matrix of (A_e, col(C_e,i)) = %d of %d" % (np.linalg.matrix_rank(O), n))

    P, K, L = design(args.alpha, args.q, args.c)
    Acl = global_continuous(K, L)
    ev = np.linalg.eigvals(Acl)
    avg = np.linalg.eigvals(Ae - P @ Cs.T @ Cs)
    G, bias = global_sampled(K, L, args.h)
    rho = max(abs(np.linalg.eigvals(G)))
    rho_d = max(abs(np.linalg.eigvals(global_sampled_delayed(K, L, args.h))))
    kn = [np.linalg.norm(k, 2) for k in K]
    slow = max(ev.real)
    print("# design: alpha = %g, Q = %g I, L = -%g I8, h = %g s" % (args.alpha, args.q, args.c, args.h))
    print("# max Re eig(A_e - P C^T C) (network average)   = %.4f" % max(avg.real))
    print("# max Re eig(A_cl) (continuous global error)   = %.4f" % slow)
    print("# min Re eig(A_cl)                             = %.4f" % min(ev.real))
    print("# spectral radius of the sampled error matrix   = %.8f  (= e^{%.4f h})" % (rho, math.log(rho) / args.h))
    print("# ... with neighbour estimates one step late    = %.8f  (= e^{%.4f h})" % (rho_d, math.log(rho_d) / args.h))
    print("# ||bias map z_k -> e_{k+1}||_2 per step (O(h^2)) = %.3g" % np.linalg.norm(bias, 2))
    print("# ||K_i||_2 =", ", ".join("%.3f" % v for v in kn), "  ||L||_2 = %g" % args.c)
    run = simulate(K, L, args.h)
    print("# noise-free sampled run (x0 = 5, d0 = 0.3, zhat0 = 0): t, rms_i ||zhat_i - z||, ||z||")
    for t, e, zn in run:
        if t in (0.0, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0):
            print("#   t = %4.0f s   error %.3e   |z| %.3f" % (t, e, zn))
    ok = slow <= -0.5 and rho < 1.0 and rho_d < 1.0 and max(kn) < 50
    print("# checks (Re <= -0.5, rho < 1, delayed rho < 1, ||K|| < 50):", "PASS" if ok else "FAIL")
    print("agents:")
    for i in range(N):
        print("  - id: %d" % (i + 1))
        print("    luenberger:")
        print("      augmented: true")
        print("      K:   # 8x2")
        print(yaml_matrix(K[i], 8))
        print("      L:   # 8x8 = -%g I8" % args.c)
        print(yaml_matrix(L, 8))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
