"""Independent high-accuracy reference for a two-disk collision (not the code under test).

The granudiff contact model (README "The model") written again as an ODE with phases, solved by
scipy's DOP853 at rtol 1e-12 with event location:
  overlap delta = R0 + R1 - |x0 - x1|, n = (x0 - x1)/|x0 - x1|, t = (-n_y, n_x),
  lever arms l_k = R_k - delta/2, v_n = (v0 - v1).n, v_t = (v0 - v1).t - (l0 w0 + l1 w1),
  F_n = max(0, Kn delta^1.5 - gamma_n v_n) (clamped total normal force),
  F_t = -Kt delta^0.5 s, ds/dt = v_t while |F_t| < mu F_n (sticking),
  s = sigma mu F_n / (Kt delta^0.5) on the Coulomb cap (sliding, sigma = sign of s) until the
  cap grows faster than the trial history (sigma v_t < d cap/dt): sticking again;
  history erased at release and while the normal force is clamped to 0.
Force on disk 0: F_n n + F_t t (disk 1 the opposite); torques tau_k = -l_k F_t; I = m R^2/2.
"""
import numpy as np
from scipy.integrate import solve_ivp

RTOL, ATOL = 1e-12, 1e-14


class Pair:
    def __init__(self, kn=2e5, kt=2e5, mu=0.1, gamma_n=5.0, radii=(0.5, 0.7), mass=1.0):
        self.kn, self.kt, self.mu, self.g = kn, kt, mu, gamma_n
        self.r0, self.r1 = radii
        self.m = mass
        self.i0, self.i1 = mass * self.r0**2 / 2, mass * self.r1**2 / 2

    # y = [x0, y0, x1, y1, vx0, vy0, vx1, vy1, w0, w1, s]
    def geometry(self, y):
        dx, dy = y[0] - y[2], y[1] - y[3]
        d = np.hypot(dx, dy)
        n = np.array([dx, dy]) / d
        t = np.array([-n[1], n[0]])
        delta = self.r0 + self.r1 - d
        dv = np.array([y[4] - y[6], y[5] - y[7]])
        l0, l1 = self.r0 - delta / 2, self.r1 - delta / 2
        vn = dv @ n
        vt = dv @ t - (l0 * y[8] + l1 * y[9])
        return d, n, t, delta, dv, l0, l1, vn, vt

    def normal_raw(self, y):
        d, n, t, delta, dv, l0, l1, vn, vt = self.geometry(y)
        return self.kn * max(delta, 0) ** 1.5 - self.g * vn

    def cap_and_rate(self, y):
        """Coulomb cap on s and its time derivative (sliding phase, F_t = -sigma mu F_n)."""
        d, n, t, delta, dv, l0, l1, vn, vt = self.geometry(y)
        fn = self.normal_raw(y)
        fn = self.normal_raw(y)
        # cap = (mu/Kt) (Kn delta - gamma_n v_n delta^-1/2): no singularity at onset when elastic
        dvn = fn * 2 / self.m + (dv @ t) ** 2 / d  # (a0 - a1).n + |dv_t|^2 / d
        cap = self.mu / self.kt * (self.kn * delta)
        dcap = self.mu / self.kt * (self.kn * (-vn))
        if self.g > 0:
            cap -= self.mu / self.kt * self.g * vn / np.sqrt(delta)
            dcap -= self.mu / self.kt * self.g * (dvn / np.sqrt(delta) + 0.5 * vn * vn * delta**-1.5)
        return cap, dcap, vt

    def rhs(self, y, phase, sigma):
        d, n, t, delta, dv, l0, l1, vn, vt = self.geometry(y)
        fn, ft, ds = 0.0, 0.0, 0.0
        if phase in ("stick", "slip"):
            fn = self.normal_raw(y)
            if phase == "stick":
                ft = -self.kt * np.sqrt(max(delta, 0)) * y[10]
                ds = vt
            else:
                ft = -sigma * self.mu * fn
        f = fn * n + ft * t
        out = np.zeros(11)
        out[0:4] = y[4:8]
        out[4:6] = f / self.m
        out[6:8] = -f / self.m
        out[8] = -l0 * ft / self.i0
        out[9] = -l1 * ft / self.i1
        out[10] = ds
        return out


def onset(pair, y):
    """Time of first contact in free flight (None if the disks miss)."""
    dx, dy = y[0] - y[2], y[1] - y[3]
    ux, uy = y[4] - y[6], y[5] - y[7]
    big = pair.r0 + pair.r1
    a, b, c = ux * ux + uy * uy, 2 * (dx * ux + dy * uy), dx * dx + dy * dy - big * big
    disc = b * b - 4 * a * c
    if a == 0 or disc < 0:
        return None
    t = (-b - np.sqrt(disc)) / (2 * a)
    return t if t >= 0 else None


def drift(y, dt):
    y = y.copy()
    y[0:4] += y[4:8] * dt
    return y


def collide(pair, y0, t_end):
    """Integrates from t = 0 to t_end. Returns the final state, onset and release times, and the
    number of phases passed (stick, slip, clamp)."""
    y = np.array(y0, dtype=float)
    t_on = onset(pair, y)
    if t_on is None:
        return dict(y=drift(y, t_end), t_on=np.nan, t_off=np.nan, phases=[])
    y = drift(y, t_on)
    t = t_on
    y[10] = 0.0
    d, n, tt, delta, dv, l0, l1, vn, vt = pair.geometry(y)
    # Phase at onset: with damping the cap is infinite at delta -> 0 (stick); elastic contacts
    # stick iff |v_t| < mu (Kn/Kt) |v_n| (s ~ v_t tau against cap ~ mu Kn |v_n| tau / Kt).
    if pair.mu == 0 or pair.kt == 0:
        phase, sigma = "slip", 0.0  # no tangential force: mu = 0 makes the sliding force 0
    elif pair.g > 0 or abs(vt) < pair.mu * pair.kn / pair.kt * abs(vn):
        phase, sigma = "stick", 0.0
    else:
        phase, sigma = "slip", np.sign(vt)
    phases = [phase]
    t_off = np.nan
    while True:
        ev = []

        def release(tau, yy):
            return pair.r0 + pair.r1 - np.hypot(yy[0] - yy[2], yy[1] - yy[3])

        release.terminal, release.direction = True, -1
        ev.append(release)
        if phase != "clamp" and pair.g > 0:
            def clamp(tau, yy):
                return pair.normal_raw(yy)

            clamp.terminal, clamp.direction = True, -1
            ev.append(clamp)
        if phase == "stick":
            def to_slip(tau, yy):
                d_, n_, t_, de, dv_, a, b, vn_, vt_ = pair.geometry(yy)
                return pair.mu * pair.normal_raw(yy) - pair.kt * np.sqrt(max(de, 0)) * abs(yy[10])

            to_slip.terminal, to_slip.direction = True, -1
            ev.append(to_slip)
        if phase == "slip" and sigma != 0:
            def to_stick(tau, yy):
                cap, dcap, vt_ = pair.cap_and_rate(yy)
                return sigma * vt_ - dcap

            to_stick.terminal, to_stick.direction = True, -1
            ev.append(to_stick)
        sol = solve_ivp(lambda tau, yy: pair.rhs(yy, phase, sigma), (t, t_end), y,
                        method="DOP853", rtol=RTOL, atol=ATOL, events=ev, dense_output=False)
        y = sol.y[:, -1].copy()
        t = sol.t[-1]
        if sol.status == 0:
            break  # reached t_end in contact
        hit = [k for k, te in enumerate(sol.t_events) if len(te)]
        name = ev[hit[0]].__name__
        if name == "release":
            t_off = t
            y[10] = 0.0
            y = drift(y, t_end - t)
            break
        if name == "clamp":
            phase, sigma = "clamp", 0.0
            y[10] = 0.0
        elif name == "to_slip":
            sigma = np.sign(y[10])
            phase = "slip"
        elif name == "to_stick":
            cap, dcap, vt_ = pair.cap_and_rate(y)
            y[10] = sigma * cap
            phase, sigma = "stick", 0.0
        phases.append(phase)
        if len(phases) > 1000:
            raise RuntimeError("phase chattering in the reference")
    return dict(y=y, t_on=t_on, t_off=t_off, phases=phases)


def observables(y_final, y_init):
    """What the study compares: restitution along the initial line of centres (the x axis), the
    final spins, and (from collide) the contact duration."""
    dv0 = y_init[4] - y_init[6]
    dv1 = y_final[4] - y_final[6]
    return dict(e=-dv1 / dv0, w0=y_final[8], w1=y_final[9], vt=y_final[5] - y_final[7])


if __name__ == "__main__":
    # Self-check against the closed forms and the quoted reference values.
    for g, v0, expect in [(5.0, 0.5, 0.893413), (5.0, 2.0, 0.917565)]:
        p = Pair(mu=0.0, gamma_n=g)
        y0 = [4.0, 5.0, 5.2 + 1e-3, 5.0, v0 / 2, 0, -v0 / 2, 0, 0, 0, 0]
        r = collide(p, y0, 0.2)
        print("gamma_n", g, "v0", v0, "e", observables(r["y"], y0)["e"], "expected", expect)
    p = Pair(mu=0.0, gamma_n=0.0)
    v0 = 2.0
    y0 = [4.0, 5.0, 5.2 + 1e-3, 5.0, v0 / 2, 0, -v0 / 2, 0, 0, 0, 0]
    r = collide(p, y0, 0.2)
    dm = (5 * 0.5 * v0**2 / (4 * 2e5)) ** 0.4
    print("elastic t_c", r["t_off"] - r["t_on"], "closed form", 2.943275 * dm / v0,
          "e", observables(r["y"], y0)["e"])
