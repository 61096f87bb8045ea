"""The coupled Newmark step (seed Art. 9; Eq. 1, 4, 5, 16-18): arrays in, arrays out.

Bridge ``M ÿ + C ẏ + K y = Qᵀ P`` and vehicle ``M_v q̈ + C_v q̇ + K_v q = −Lᵀ S``
are integrated together by Newmark's method (β, γ = 1/2). The bridge's
effective matrix is constant and inverted once; each step then reduces to a
small dense system for the contact spring forces ``S`` (one per axle or
wheel), solved directly — the seed's fixed-point iteration converges to the
same solution. The friction state of each axle is found by an active-set pass
over the contact laws (return mapping of the slider, or the seed's four-case
rule), so the law holds exactly at the end of every step.

Compiled with numba (cached); ``NUMBA_DISABLE_JIT=1`` runs the same code in
Python and gives the same numbers.
"""

from __future__ import annotations

import numpy as np
from numba import njit

LAW_EXACT = 0
LAW_SEED = 1

STATUS_OK = 0
STATUS_DIVERGED = 1


@njit(cache=True)
def _law_coefficients(law, mode, kt, ks, flim, us, s_prev, u_prev):  # type: ignore[no-untyped-def]
    """Affine contact law S = c + k·u of one contact in the given mode."""
    kts = kt if np.isinf(ks) else kt * ks / (kt + ks)
    if flim == 0.0:  # μ = 0: tires and suspension always in series
        if law == LAW_EXACT:
            return 0.0, kts
        return s_prev - kts * u_prev, kts
    if law == LAW_EXACT:
        if mode == 0:
            return -kt * us, kt
        return mode * flim * kt / (kt + ks), kts
    # seed rule: P_{s+1} = P_s + k (u_{s+1} - u_s)
    k = kt if mode == 0 else kts
    return s_prev - k * u_prev, k


@njit(cache=True)
def integrate(  # noqa: PLR0913, PLR0915
    dt,
    beta,
    gamma,
    m_b,
    c_b,
    k_b,
    keff_inv,
    m_v,
    c_v,
    k_v,
    kveff_inv,
    l_map,
    q_all,
    h_all,
    d_all,
    m_u,
    p_st,
    kt,
    ks,
    flim,
    c_contact,
    law,
    y0,
    v0,
    q0,
    qd0,
    s0,
    us0,
    uu0,
    ul0,
    divergence_limit,
):
    """Integrate over the positions of ``q_all`` (steps+1, nc, n).

    Returns y, v, a (steps+1, n); q (steps+1, nq); P, S, u (steps+1, nc);
    mode (steps+1, nc) (0 stick or tire only, ±1 slipping); status and the
    step where it stopped.
    """
    n_steps = q_all.shape[0] - 1
    nb = m_b.size
    nq = m_v.shape[0]
    nc = p_st.size
    dt2 = dt * dt
    ib = 1.0 / (beta * dt2)
    ig = gamma / (beta * dt)

    y = np.zeros((n_steps + 1, nb))
    v = np.zeros((n_steps + 1, nb))
    a = np.zeros((n_steps + 1, nb))
    q = np.zeros((n_steps + 1, nq))
    qd = np.zeros((n_steps + 1, nq))
    qa = np.zeros((n_steps + 1, nq))
    p_hist = np.zeros((n_steps + 1, nc))
    s_hist = np.zeros((n_steps + 1, nc))
    u_hist = np.zeros((n_steps + 1, nc))
    mode_hist = np.zeros((n_steps + 1, nc), dtype=np.int64)

    # State at entry.
    y[0] = y0
    v[0] = v0
    q[0] = q0
    qd[0] = qd0
    s_hist[0] = s0
    p_hist[0] = p_st + s0
    us = us0.copy()
    uu = uu0.copy()
    ul = ul0.copy()
    q0m = q_all[0]
    h0 = h_all[0]
    u_hist[0] = l_map @ q0 + d_all[0] - q0m @ y0 - h0 @ p_hist[0]
    a[0] = (q0m.T @ p_hist[0] - k_b @ y0 - c_b @ v0) / m_b
    qa[0] = np.linalg.solve(m_v, -(l_map.T @ s0) - k_v @ q0 - c_v @ qd0)
    mode = np.zeros(nc, dtype=np.int64)
    udot = l_map @ qd0

    gv = kveff_inv @ l_map.T  # (nq, nc)
    psi = l_map @ gv  # (nc, nc)
    has_unsprung = False
    for i in range(nc):
        if m_u[i] != 0.0:
            has_unsprung = True
    eye = np.eye(nc)
    max_passes = 2 * nc + 4

    for s in range(n_steps):
        qm = q_all[s + 1]
        hm = h_all[s + 1]
        yhat = y[s] + dt * v[s] + (0.5 - beta) * dt2 * a[s]
        vhat = v[s] + (1.0 - gamma) * dt * a[s]
        rb = m_b * yhat * ib + c_b @ (ig * yhat - vhat)
        y_r = keff_inv @ rb
        g = keff_inv @ qm.T  # (nb, nc)
        phi = qm @ g + hm
        qhat = q[s] + dt * qd[s] + (0.5 - beta) * dt2 * qa[s]
        qdhat = qd[s] + (1.0 - gamma) * dt * qa[s]
        rv = m_v @ qhat * ib + c_v @ (ig * qhat - qdhat)
        q_r = kveff_inv @ rv

        if has_unsprung:
            dmat = np.diag(m_u * ib)
            amat = eye - dmat @ (phi - hm)
            amat_inv = np.ascontiguousarray(np.linalg.inv(amat))
            bvec = p_st + dmat @ (qm @ (y_r - yhat))
        else:
            amat_inv = eye.copy()
            bvec = p_st.copy()
        # u = w - Z S  (contact shortening, a function of the spring forces)
        w = l_map @ q_r + d_all[s + 1] - qm @ y_r - phi @ (amat_inv @ bvec)
        zmat = psi + phi @ amat_inv
        u_prev = u_hist[s]
        s_prev = s_hist[s] - c_contact * udot
        s_new = np.zeros(nc)
        u_new = np.zeros(nc)
        for _ in range(max_passes):
            cvec = np.zeros(nc)
            kvec = np.zeros(nc)
            for i in range(nc):
                ci, ki = _law_coefficients(law[i], mode[i], kt[i], ks[i], flim[i], us[i], s_prev[i], u_prev[i])
                if c_contact[i] != 0.0:
                    # dashpot across the assembly, trapezoidal rate u̇₁ = 2(u₁ − u₀)/Δt − u̇₀
                    kc = 2.0 * c_contact[i] / dt
                    ci = ci - kc * u_prev[i] - c_contact[i] * udot[i]
                    ki = ki + kc
                cvec[i] = ci
                kvec[i] = ki
            lhs = eye + np.diag(kvec) @ zmat
            rhs = cvec + kvec * w
            s_new = np.linalg.solve(lhs, rhs)
            u_new = w - zmat @ s_new
            changed = False
            for i in range(nc):
                if np.isinf(flim[i]) or np.isinf(ks[i]) or flim[i] == 0.0:
                    continue
                spring = s_new[i] - c_contact[i] * (2.0 * (u_new[i] - u_prev[i]) / dt - udot[i])
                if law[i] == LAW_EXACT:
                    if mode[i] == 0:
                        f = spring - ks[i] * us[i]
                        if abs(f) > flim[i] * (1.0 + 1e-12):
                            mode[i] = 1 if f > 0 else -1
                            changed = True
                    else:
                        us_new = (kt[i] * u_new[i] - mode[i] * flim[i]) / (kt[i] + ks[i])
                        if mode[i] * (us_new - us[i]) < 0.0:
                            mode[i] = 0
                            changed = True
                else:
                    du = u_new[i] - u_prev[i]
                    want = 0
                    if du > 0.0 and u_new[i] > uu[i]:
                        want = 1
                    elif du < 0.0 and u_new[i] <= ul[i]:
                        want = -1
                    if want != mode[i]:
                        mode[i] = want
                        changed = True
            if not changed:
                break

        # Commit the friction state.
        for i in range(nc):
            if np.isinf(flim[i]) or np.isinf(ks[i]) or flim[i] == 0.0:
                continue
            if law[i] == LAW_EXACT:
                if mode[i] != 0:
                    us[i] = (kt[i] * u_new[i] - mode[i] * flim[i]) / (kt[i] + ks[i])
            elif mode[i] != 0:
                du = u_new[i] - u_prev[i]
                uu[i] += du
                ul[i] += du
        p_new = amat_inv @ (bvec + s_new)
        y1 = y_r + g @ p_new
        a1 = (y1 - yhat) * ib
        q1 = q_r - gv @ s_new
        qa1 = (q1 - qhat) * ib
        y[s + 1] = y1
        a[s + 1] = a1
        v[s + 1] = vhat + gamma * dt * a1
        q[s + 1] = q1
        qa[s + 1] = qa1
        qd[s + 1] = qdhat + gamma * dt * qa1
        p_hist[s + 1] = p_new
        s_hist[s + 1] = s_new
        u_hist[s + 1] = u_new
        mode_hist[s + 1] = mode
        udot = 2.0 * (u_new - u_prev) / dt - udot
        big = 0.0
        for j in range(nb):
            if not np.isfinite(y1[j]):
                big = np.inf
            elif abs(y1[j]) > big:
                big = abs(y1[j])
        if big > divergence_limit:
            return y, v, a, q, p_hist, s_hist, u_hist, mode_hist, STATUS_DIVERGED, s + 1
    return y, v, a, q, p_hist, s_hist, u_hist, mode_hist, STATUS_OK, n_steps
