"""Work-precision of two-disk collisions: every stepper (arkode: every table at fixed steps, and
dormand-prince adaptive over tolerances) against the independent reference two_disk_reference.py
(DOP853, rtol 1e-12, event location) and the elastic closed forms.

Cases (small R = 0.5 and large R = 0.7 disk, m = 1, Kn = Kt = 2e5, relative normal speed 2):
  elastic   head-on, gamma_n = 0, mu = 0: e = 1, t_c = 2.943275 delta_max / v0,
            delta_max = (5 m_eff v0^2 / (4 Kn))^(2/5) (closed forms; 2.943275 = 2 int_0^1
            (1 - x^(5/2))^(-1/2) dx)
  damped    head-on, gamma_n = 5, mu = 0 (reference e = 0.917565)
  sliding   oblique, gamma_n = 5, mu = 0.1, tangential relative speed 1: gross sliding
  sticking  oblique, gamma_n = 5, mu = 0.1, tangential relative speed 0.3: stick, slip, stick,
            slip, clamp
Observables (the same function of the final state for code and reference): e = -(final
relative x velocity)/(initial one), along the initial line of centres; final spins w0, w1; the
contact duration (code: linear interpolation of the gap between trajectory frames, every step;
arkode in two-disk scenes: its located events, /collision).
"""
import csv
import os
import sys
import tempfile

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import granudiff  # noqa: E402
import two_disk_reference as ref  # noqa: E402

SCENE = os.path.join(ROOT, "studies", "scenes", "two-disk.toml")

V0 = 2.0
GAP = 1e-3
T_END = 0.02  # onset at 5e-4, release near 0.0167
CASES = {
    "elastic": dict(gamma_n=0.0, mu=0.0, u=0.0),
    "damped": dict(gamma_n=5.0, mu=0.0, u=0.0),
    "sliding": dict(gamma_n=5.0, mu=0.1, u=1.0),
    "sticking": dict(gamma_n=5.0, mu=0.1, u=0.3),
}
TC = 0.0161  # contact duration at v0 = 2; steps are TC / 2^k


def initial(case):
    u = CASES[case]["u"]
    return [4.0, 5.0, 5.2 + GAP, 5.0, V0 / 2, u / 2, -V0 / 2, -u / 2, 0.0, 0.0, 0.0]


def reference(case):
    c = CASES[case]
    p = ref.Pair(mu=c["mu"], gamma_n=c["gamma_n"])
    y0 = initial(case)
    r = ref.collide(p, y0, T_END)
    o = ref.observables(r["y"], y0)
    o["tc"] = r["t_off"] - r["t_on"]
    if case == "elastic":  # the closed forms, which the reference must reproduce
        o["tc_closed"] = granudiff.contact.hertz_collision_time(2e5, 0.5, V0)
    return o


def configurations(quick):
    ks = [4, 6, 8] if quick else [3, 4, 5, 6, 7, 8, 9, 10]
    steppers = ["verlet", "heun"] if quick else ["verlet", "heun", "euler", "baoab", "gjf"]
    for s in steppers:
        for k in ks:
            yield dict(label=s, stepper=s, dt=TC / 2**k)
    if quick:
        return
    for table in ["heun-euler", "bogacki-shampine", "dormand-prince", "verner", "fehlberg"]:
        for k in ks:
            yield dict(label=f"arkode {table}", stepper="arkode", table=table, dt=TC / 2**k)
    for rtol in [1e-4, 1e-6, 1e-8, 1e-10, 1e-12]:
        yield dict(label="arkode dormand-prince adaptive", stepper="arkode", adaptive=True,
                   rtol=rtol, atol=rtol * 1e-2, dt=TC / 8)


def contact_duration(run):
    collision = run.group("collision")
    if collision is not None and "t_end" in collision.attrs:
        a = collision.attrs
        return float(a["t_end"] - a["t_start"])
    x = run.trajectory["position"]
    t = run.trajectory["time"]
    g = np.hypot(x[:, 0, 0] - x[:, 1, 0], x[:, 0, 1] - x[:, 1, 1]) - 1.2
    inside = np.nonzero(g < 0)[0]
    if len(inside) == 0:
        return np.nan
    a, b = inside[0], inside[-1]
    t_on = t[a - 1] + (t[a] - t[a - 1]) * g[a - 1] / (g[a - 1] - g[a])
    t_off = t[b] + (t[b + 1] - t[b]) * g[b] / (g[b] - g[b + 1])
    return t_off - t_on


def measure(case, cfg, scratch):
    c = CASES[case]
    y0 = initial(case)
    steps = int(round(T_END / cfg["dt"]))
    sets = {"contact.gamma_n": c["gamma_n"], "contact.mu": c["mu"],
            "initial.position": [[y0[0], y0[1]], [y0[2], y0[3]]],
            "initial.velocity": [[y0[4], y0[5]], [y0[6], y0[7]]],
            "integrator.stepper": cfg["stepper"], "integrator.dt": cfg["dt"],
            "run.steps": steps, "run.trajectory_every": 1, "run.check_every": 1}
    for key in ["table", "adaptive", "rtol", "atol"]:
        if key in cfg:
            sets[f"integrator.{key}"] = cfg[key]
    with tempfile.TemporaryDirectory(dir=scratch) as here:  # a run's files, gone after it
        try:
            run = granudiff.run(SCENE, sets, out=os.path.join(here, "two.h5"))
        except granudiff.RunError as e:
            if e.returncode != 3:  # 3: the run went unstable (README "Running a scene")
                raise
            return None
        v = run.final["velocity"]
        w = run.final["omega"]
        row = dict(e=-(v[0, 0] - v[1, 0]) / (y0[4] - y0[6]), w0=w[0], w1=w[1],
                   tc=contact_duration(run), **cost(run))
    return row


def cost(run):
    """Force evaluations and production wall seconds of a run (README "Output"): /summary
    force_evaluations, every stepper's one cost count (ARKODE: its right-hand-side calls and
    projections; /integrator rhs_evaluations is ARKODE's own statistic, not this)."""
    return dict(force_evaluations=float(run.summary["force_evaluations"]),
                production_seconds=float(run.timing["production_seconds"]))


def study(outdir, scratch, quick=False):
    rows = []
    for case in CASES:
        r = reference(case)
        for cfg in configurations(quick):
            m = measure(case, cfg, scratch)
            base = dict(case=case, label=cfg["label"], stepper=cfg["stepper"], dt=cfg["dt"],
                        rtol=cfg.get("rtol", ""))
            if m is None:
                rows.append(dict(base, unstable=1))
                continue
            rows.append(dict(base, unstable=0, **m,
                             e_ref=r["e"], w0_ref=r["w0"], w1_ref=r["w1"], tc_ref=r["tc"],
                             err_e=abs(m["e"] - r["e"]),
                             err_w=max(abs(m["w0"] - r["w0"]), abs(m["w1"] - r["w1"])),
                             err_tc=abs(m["tc"] - r["tc"]) / r["tc"]))
    path = os.path.join(outdir, "two_disk.csv")
    keys = sorted({k for row in rows for k in row}, key=lambda k: (k not in ("case", "label"), k))
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    return rows, {case: reference(case) for case in CASES}
