"""Friction laws and plants for the identification suite, written from the papers' equations
(not from stiction's code) and simulated by scipy: smooth laws (LuGre, Dahl, elasto-plastic)
by Radau at rtol 1e-12; the set-valued ones (Stribeck with true stick, Maxwell-slip elements)
by a mode machine whose switches are located by solve_ivp's events.

Units SI: x [m], v [m/s], forces [N]. Sign: the friction force opposes the motion,
m x'' = F_applied - F_friction.
"""
import math

import numpy as np
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-12, 1e-15
METHOD = "Radau"  # of the smooth laws (anchor.py uses LSODA, as a user would for speed)


def gauss(fc, fs, vs, v):
    """Stribeck curve g(v) = Fc + (Fs - Fc) exp(-(v/vs)^2) (LuGre paper eq. 3)."""
    return fc + (fs - fc) * math.exp(-((v / vs) ** 2))


class Plant:
    """m x'' = u_applied(t, x, v, I) - k x + k_rig (y0 + vp t - x) - F.

    kind: mass | spring | rig | pid. `u(t)` is the open-loop force; the PID's states are
    I = int e dt with e = r - x, u = kp e + ki I + kd (r' - v)."""

    def __init__(self, kind, m, k=0.0, vp=0.0, pid=None, u=None, r=None):
        self.kind, self.m, self.k, self.vp, self.pid, self.u, self.r = kind, m, k, vp, pid, u, r

    def n_ctrl(self):
        return 1 if self.kind == "pid" else 0

    def applied(self, t, x, v, c):
        """Everything but friction (and the inertia): the force on the mass [N]."""
        if self.kind == "pid":
            kp, ki, kd = self.pid
            r, rd = self.r(t)
            return kp * (r - x) + ki * c[0] + kd * (rd - v)
        if self.kind == "rig":
            return self.k * (self.vp * t - x)
        return self.u(t) - self.k * x

    def ctrl_rates(self, t, x):
        if self.kind == "pid":
            return [self.r(t)[0] - x]
        return []


def smooth_law(name, p):
    """(n_states, force(v, z, zdot), zdot(v, z)) of a smooth dynamic law."""
    if name == "lugre":
        s0, s1, s2, fc, fs, vs = (p[k] for k in ("sigma0", "sigma1", "sigma2", "fc", "fs", "vs"))

        def zdot(v, z):
            return v - s0 * abs(v) * z / gauss(fc, fs, vs, v)

        return lambda v, z, zd: s0 * z + s1 * zd + s2 * v, zdot
    if name == "elasto_plastic":
        s0, s1, s2, fc, fs, vs, zba = (p[k] for k in ("sigma0", "sigma1", "sigma2", "fc", "fs", "vs", "z_ba"))

        def alpha(z, v):
            if v == 0.0 or np.sign(z) != np.sign(v):
                return 0.0
            zss = gauss(fc, fs, vs, v) / s0
            a = abs(z)
            if a <= zba:
                return 0.0
            if a >= zss:
                return 1.0
            return 0.5 * math.sin(math.pi * (a - 0.5 * (zss + zba)) / (zss - zba)) + 0.5

        def zdot(v, z):
            if v == 0.0:
                return 0.0
            zss = math.copysign(gauss(fc, fs, vs, v) / s0, v)
            return v * (1.0 - alpha(z, v) * z / zss)

        return lambda v, z, zd: s0 * z + s1 * zd + s2 * v, zdot
    if name == "dahl":
        sg, fc, ii = p["sigma"], p["fc"], p["i"]

        def zdot(v, F):  # the state is the force itself (Dahl 1975)
            s = 1.0 - F / fc * np.sign(v)
            return sg * v * abs(s) ** ii * np.sign(s)

        return lambda v, F, zd: F, zdot
    raise ValueError(name)


def simulate_smooth(plant, law, p, t):
    force, zdot = smooth_law(law, p)
    nc = plant.n_ctrl()

    def f(tt, y):
        x, v = y[0], y[1]
        c, z = y[2 : 2 + nc], y[2 + nc]
        zd = zdot(v, z)
        a = (plant.applied(tt, x, v, c) - force(v, z, zd)) / plant.m
        return [v, a, *plant.ctrl_rates(tt, x), zd]

    y0 = np.zeros(3 + nc)
    sol = solve_ivp(f, (t[0], t[-1]), y0, method=METHOD, rtol=RTOL, atol=ATOL, t_eval=t)
    if sol.status != 0:
        raise RuntimeError(f"scipy failed: {sol.message}")
    return sol.y[0]


def simulate_stribeck(plant, p, t):
    """Stribeck map with true stick: slip+ / stuck / slip- with located switches."""
    fc, fs, vs, s2 = p["fc"], p["fs"], p["vs"], p["sigma2"]
    nc = plant.n_ctrl()

    def slip_rhs(s):
        def f(tt, y):
            x, v, c = y[0], y[1], y[2:]
            F = s * (fc + (fs - fc) * math.exp(-((v / vs) ** 2))) + s2 * v
            return [v, (plant.applied(tt, x, v, c) - F) / plant.m, *plant.ctrl_rates(tt, x)]

        return f

    def stick_rhs(tt, y):
        return [0.0, 0.0, *plant.ctrl_rates(tt, y[0])]

    return _hybrid(plant, t, nc, slip_rhs, stick_rhs, fs)


def _hybrid(plant, t, nc, slip_rhs, stick_rhs, fs):
    y = np.zeros(2 + nc)
    t0, T = t[0], t[-1]
    out = np.full(len(t), np.nan)

    def mode_at_rest(tt, y):
        fa = plant.applied(tt, y[0], 0.0, y[2:])
        return 0 if abs(fa) <= fs else int(np.sign(fa))

    mode = mode_at_rest(t0, y)
    while t0 < T:
        if mode == 0:
            def ev_up(tt, yy):
                return plant.applied(tt, yy[0], 0.0, yy[2:]) - fs

            def ev_dn(tt, yy):
                return plant.applied(tt, yy[0], 0.0, yy[2:]) + fs

            ev_up.terminal = ev_dn.terminal = True
            ev_up.direction, ev_dn.direction = 1, -1
            events, rhs = [ev_up, ev_dn], stick_rhs
        else:
            def ev_v(tt, yy):
                return yy[1]

            ev_v.terminal = True
            ev_v.direction = -mode
            events, rhs = [ev_v], slip_rhs(mode)
        sel = (t >= t0) & (t <= T)
        # a stuck phase has a zero right-hand side: without a cap one step would jump over the
        # break-away (events are seen as sign changes between steps)
        sol = solve_ivp(rhs, (t0, T), y, method="DOP853", rtol=RTOL, atol=ATOL, events=events, dense_output=True,
                        max_step=t[1] - t[0])
        if sol.status < 0:
            raise RuntimeError(sol.message)
        t1 = sol.t[-1]
        k = sel & (t <= t1)
        if k.any():
            out[k] = sol.sol(t[k])[0]
        y = sol.y[:, -1].copy()
        if sol.status == 1:
            y[1] = 0.0
            if mode == 0:
                fa = plant.applied(t1, y[0], 0.0, y[2:])
                mode = int(np.sign(fa))
            else:
                m2 = mode_at_rest(t1, y)
                mode = m2
        t0 = t1
        if sol.status == 0:
            break
    return out


def simulate_maxwell(plant, p, t):
    """Maxwell-slip elements (Lampaert et al. 2003): F = sum k_i z_i + sigma2 v; element i
    follows the motion (dz_i = v) until |k_i z_i| = w_i, then slips (held) until v reverses."""
    k = np.array(p["k"])
    w = np.array(p["w"])
    s2 = p["sigma2"]
    n = len(k)
    nc = plant.n_ctrl()
    y = np.zeros(2 + nc + n)
    sat = np.zeros(n, dtype=int)
    t0, T = t[0], t[-1]
    out = np.full(len(t), np.nan)

    while t0 < T:
        free = sat == 0

        def f(tt, yy, free=free):
            x, v, c, z = yy[0], yy[1], yy[2 : 2 + nc], yy[2 + nc :]
            F = float(k @ z) + s2 * v
            dz = np.where(free, v, 0.0)
            return [v, (plant.applied(tt, x, v, c) - F) / plant.m, *plant.ctrl_rates(tt, x), *dz]

        events = []
        for i in range(n):
            if sat[i] == 0:
                for s in (1, -1):
                    def e(tt, yy, i=i, s=s):
                        return k[i] * yy[2 + nc + i] - s * w[i]

                    e.terminal, e.direction = True, s
                    e.info = (i, s)
                    events.append(e)
            else:
                def e(tt, yy, s=sat[i]):
                    return yy[1]

                e.terminal, e.direction = True, -sat[i]
                e.info = (i, 0)
                events.append(e)
        sol = solve_ivp(f, (t0, T), y, method="DOP853", rtol=RTOL, atol=ATOL, events=events, dense_output=True,
                        max_step=t[1] - t[0])
        if sol.status < 0:
            raise RuntimeError(sol.message)
        t1 = sol.t[-1]
        kk = (t >= t0) & (t <= t1)
        if kk.any():
            out[kk] = sol.sol(t[kk])[0]
        y = sol.y[:, -1].copy()
        if sol.status == 1:
            saturated_one = False
            for j, te in enumerate(sol.t_events):
                if len(te):
                    i, s = events[j].info
                    saturated_one |= s != 0
                    if s == 0:
                        # the motion reversed: every element slipping with it sticks again
                        for q in range(n):
                            if sat[q] != 0 and sat[q] == events[j].direction * -1:
                                sat[q] = 0
                    else:
                        sat[i] = s
                        y[2 + nc + i] = s * w[i] / k[i]
            # elements that left their limits together (Masing: at one reversal) reach them
            # again at one position: the located event fires for one of them, and the others
            # may sit a rounding error past their limit, where no sign change would ever be seen
            # (after a saturation only: at a reversal v is a rounding error from zero, and the
            # elements it just released must stay released)
            v1 = y[1]
            for q in range(n if saturated_one else 0):
                zq = y[2 + nc + q]
                if sat[q] == 0 and abs(k[q] * zq) >= w[q] * (1 - 1e-9) and np.sign(zq) == np.sign(v1):
                    sat[q] = int(np.sign(zq))
                    y[2 + nc + q] = sat[q] * w[q] / k[q]
        t0 = t1
        if sol.status == 0:
            break
    return out


def simulate(case, t):
    plant, law, p = case
    if law in ("lugre", "elasto_plastic", "dahl"):
        return simulate_smooth(plant, law, p, t)
    if law == "stribeck":
        return simulate_stribeck(plant, p, t)
    if law == "maxwell_slip":
        return simulate_maxwell(plant, p, t)
    raise ValueError(law)
