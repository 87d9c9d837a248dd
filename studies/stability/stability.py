"""Largest stable dt of every stepper on stiff and extreme scenes (README "Stability").

For each scene and stepper, bisection (geometric) on integrator.dt between a stable and an
unstable step; a run is unstable when granudiff exits with status 3 (non-finite values, an
overlap above 0.2 (R_i + R_j), or, in a scene without [agitation], the total energy grown past
kEnergyGrowth = 4 times its start: src/run/stability.hpp). The limit is also given as a fraction
of the Hertz collision time t_c at the scene's largest impact speed (integrators/
stability_limits.hpp): the head-on speed for the two-disk scenes, else twice the largest disk
speed of a run at a quarter of the largest stable dt, or the speed of the impact as deep as the largest
standing overlap when that is larger (the run layer's own measure). Linear theory, where it
exists: damped velocity Verlet on a linear spring of frequency omega and damping ratio zeta is
stable for omega h < 2 (sqrt(1 + zeta^2) - zeta); taken at the stiffest point of the Hertz
impact, omega_max = sqrt(1.5 Kn delta_max^{1/2} / m_eff), zeta = gamma_n / (2 m_eff omega_max).

Usage: studies/stability/run [--quick]   (writes studies/stability/limits.csv, stability.png)
       studies/stability/run --table studies/stability/limits.csv   (the README's table)
"""
import csv
import math
import os
import sys
import tempfile

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
import granudiff  # noqa: E402

STEPPERS = ["verlet", "heun", "euler", "baoab", "gjf", "arkode"]
FAILURES = []  # runs that ended with an exit status other than 0 and 3, counted as unstable
QUIET = {"run.observers": ["thermo"]}


delta_max = granudiff.contact.hertz_max_overlap
collision_time = granudiff.contact.hertz_collision_time


def verlet_linear_limit(kn, m_eff, v0, gamma_n):
    omega = granudiff.contact.hertz_impact_frequency(kn, m_eff, v0)
    return (2 * granudiff.contact.damping_factor(gamma_n, kn, m_eff, v0) / omega,
            granudiff.contact.damping_ratio(gamma_n, kn, m_eff, v0))


def two_disk(name, v, kn=2e5, gamma_n=5.0, mu=0.1, t_run=3.0):
    """Head-on impacts at relative speed v, repeated: the pair crosses a periodic 10 x 10 box."""
    h = v / 2
    return dict(name=name, kind="two-disk", kn=kn, gamma_n=gamma_n, v=v, t_run=t_run,
                lo=1e-5 * (2e5 / kn) ** 0.4, hi=2e-2,
                scene=os.path.join(ROOT, "studies/scenes/two-disk.toml"), unset=[],
                sets={"system.periodic": True, "contact.kn": kn, "contact.gamma_n": gamma_n,
                      "contact.mu": mu, "initial.velocity": [[h, 0], [-h, 0]]})


def packing(name, packing_file, Gamma, t_run=1.0, extra=None):
    return dict(name=name, kind="packing", kn=2e5, gamma_n=5.0, v=None, t_run=t_run,
                lo=1e-4, hi=3e-2,
                scene=os.path.join(ROOT, "studies/scenes/agitated.toml"),
                unset=["agitation.temperature"],
                sets={"initial.from": packing_file, "agitation.Gamma": Gamma, **(extra or {})})


def run(scene, stepper, dt, scratch, trajectory=False):
    """One run at dt (given to 6 digits); the Run when it succeeded, else None. Each run in its
    own folder, removed after it (an unstable run leaves its checkpoint)."""
    steps = max(200, int(math.ceil(scene["t_run"] / dt)))
    sets = dict(scene["sets"], **{"integrator.stepper": stepper,
                                  "integrator.dt": float(f"{dt:.6g}"), "run.steps": steps},
                **QUIET)
    if trajectory:
        sets["run.trajectory_every"] = max(1, steps // 10)
    with tempfile.TemporaryDirectory(dir=scratch) as here:
        try:
            r = granudiff.run(scene["scene"], sets, unset=scene["unset"],
                              out=os.path.join(here, "r.h5"))
            return trajectory_and_final(r) if trajectory else True
        except granudiff.RunError as e:
            if e.returncode != 3:
                # Another failure at this dt (a stepper error): the dt is not usable; recorded.
                FAILURES.append("%s %s dt=%.6g: exit %d: %s" % (scene["name"], stepper, dt,
                                                               e.returncode, e.message))
                print("  failure:", FAILURES[-1], flush=True)
            return None


def trajectory_and_final(r):
    """What impact_speed needs of a run, read before its file is removed."""
    return dict(velocity=r.trajectory["velocity"], position=r.final["position"],
                radius=r.final["radius"], box=r.final.attrs["box"])


def largest_stable(scene, stepper, iterations, scratch):
    lo, hi = scene["lo"], scene["hi"]
    while not run(scene, stepper, lo, scratch):
        hi, lo = lo, lo / 4
        if lo < 1e-8:
            return math.nan, math.nan
    while run(scene, stepper, hi, scratch):
        lo, hi = hi, hi * 4
        if hi > 1:
            return math.inf, math.inf
    for _ in range(iterations):
        mid = math.sqrt(lo * hi)
        if run(scene, stepper, mid, scratch):
            lo = mid
        else:
            hi = mid
    return lo, hi


def impact_speed(scene, stepper, dt, scratch):
    """Two-disk: the head-on speed. Packing: as the run layer measures it, from a stable run."""
    if scene["v"] is not None:
        return scene["v"]
    state = run(scene, stepper, dt, scratch, trajectory=True)
    assert state
    v = state["velocity"]  # frames x 2 x N or frames x N x 2
    x, r = state["position"], state["radius"]
    lx, ly = state["box"]
    speed = np.linalg.norm(v, axis=1 if v.shape[1] == 2 else 2).max()
    from scipy.spatial import cKDTree
    pts = np.mod(x.T if x.shape[0] == 2 else x, [lx, ly])
    pairs = cKDTree(pts, boxsize=[lx, ly]).query_pairs(2 * r.max(), output_type="ndarray")
    d = pts[pairs[:, 0]] - pts[pairs[:, 1]]
    d -= np.round(d / [lx, ly]) * [lx, ly]
    delta = r[pairs[:, 0]] + r[pairs[:, 1]] - np.linalg.norm(d, axis=1)
    deepest = max(0.0, delta.max())
    standing = math.sqrt(0.8 * scene["kn"] * deepest ** 2.5 / 0.5)  # impact as deep, m_eff = 1/2
    return max(2 * speed, standing)


def markdown(path):
    """The README's table from a limits CSV: largest stable dt (and / t_c) per scene and stepper."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    print("| scene | v | t_c | linear Verlet (zeta) | " + " | ".join(STEPPERS) + " |")
    print("| --- " * (4 + len(STEPPERS)) + "|")
    for s in scenes:
        cells = {r["stepper"]: r for r in rows if r["scene"] == s}
        first = cells[STEPPERS[0]]
        tc = float(first["t_c"])
        theory = float(first["verlet_linear_limit"])
        lin = ("%.3g (%.2f t_c, %.2f)" % (theory, theory / tc, float(first["zeta"]))
               if math.isfinite(theory) else "-")
        out = ["%.3g (%.3g)" % (float(cells[k]["dt_stable"]), float(cells[k]["fraction_stable"]))
               for k in STEPPERS]
        print("| %s | %.3g | %.3g | %s | %s |" % (s, float(first["impact_speed"]), tc, lin,
                                                 " | ".join(out)))


def main():
    if sys.argv[1:2] == ["--table"]:
        markdown(sys.argv[2])
        return
    quick = "--quick" in sys.argv[1:]
    here = os.path.dirname(os.path.abspath(__file__))
    scratch_root = os.path.join(ROOT, "build", "stability")
    os.makedirs(scratch_root, exist_ok=True)
    scenes = [two_disk("two-disk v=40", 40.0),
              two_disk("two-disk v=40 elastic", 40.0, gamma_n=0.0),
              two_disk("two-disk v=40 Kn=2e7", 40.0, kn=2e7),
              two_disk("two-disk v=40 overdamped", 40.0, gamma_n=1000.0),
              two_disk("two-disk v=1", 1.0, t_run=30.0)]
    if not quick:
        p83 = os.path.join(scratch_root, "packing-083.h5")
        p88 = os.path.join(scratch_root, "packing-088.h5")
        for phi, path in ((0.83, p83), (0.88, p88)):
            granudiff.prepare(os.path.join(ROOT, "studies/scenes/agitated.toml"),
                              set={"system.phi": phi}, reuse=True, force=True, out=path)
        # Gamma: the seed's packing needs 43.4 for T = 1.5 (README "The demo"), 7.2 times the
        # free-disk 4 m gamma T; the other temperatures take the same ratio.
        scenes += [packing("seed packing T=1.5", p83, 43.4),
                   packing("packing mu=0", p83, 43.4, extra={"contact.mu": 0.0}),
                   packing("packing mu=10", p83, 43.4, extra={"contact.mu": 10.0}),
                   packing("packing T=0.01", p83, 0.289),
                   packing("packing T=50", p83, 1447.0),
                   packing("packing phi=0.88", p88, 43.4, extra={"system.phi": phi88(p88)})]
    iterations = 8
    rows = []
    with tempfile.TemporaryDirectory(dir=scratch_root) as scratch:
        for scene in scenes:
            for stepper in STEPPERS:
                lo, hi = largest_stable(scene, stepper, iterations, scratch)
                # Speeds from a run well inside the stable range (near the limit a run heats up).
                v = impact_speed(scene, stepper, lo / 4, scratch) if math.isfinite(lo) else math.nan
                tc = collision_time(scene["kn"], 0.5, v)
                theory, zeta = (verlet_linear_limit(scene["kn"], 0.5, v, scene["gamma_n"])
                                if scene["kind"] == "two-disk" else (math.nan, math.nan))
                rows.append(dict(scene=scene["name"], stepper=stepper, dt_stable=lo,
                                 dt_unstable=hi, impact_speed=v, t_c=tc,
                                 fraction_stable=lo / tc, fraction_unstable=hi / tc,
                                 zeta=zeta, verlet_linear_limit=theory))
                print("%-26s %-7s dt in [%.4g, %.4g]  v %.4g  t_c %.4g  limit/t_c in [%.3f, %.3f]"
                      "  linear Verlet %.4g" % (scene["name"], stepper, lo, hi, v, tc, lo / tc,
                                                hi / tc, theory), flush=True)
    name = "limits-quick.csv" if quick else "limits.csv"
    with open(os.path.join(here, name), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: ("%.6g" % v if isinstance(v, float) else v) for k, v in r.items()})
    plot(rows, os.path.join(here, "stability-quick.png" if quick else "stability.png"))
    if FAILURES:
        print("runs that failed otherwise (exit status not 0 or 3), counted as unstable:")
        for f in FAILURES:
            print("  " + f)


def phi88(path):
    """The packing's own phi."""
    return float(granudiff.open_packing(path).packing.attrs["phi"])


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    scenes = list(dict.fromkeys(r["scene"] for r in rows))
    fig, ax = plt.subplots(figsize=(10, 0.45 * len(scenes) + 1.5))
    for k, stepper in enumerate(STEPPERS):
        ys = [i + (k - 2.5) * 0.12 for i in range(len(scenes))]
        lo = [next(r for r in rows if r["scene"] == s and r["stepper"] == stepper)
              for s in scenes]
        ax.errorbar([r["fraction_stable"] for r in lo], ys, fmt="o", ms=4, label=stepper,
                    xerr=[[0] * len(lo), [r["fraction_unstable"] - r["fraction_stable"] for r in lo]])
    for i, s in enumerate(scenes):
        r = next(r for r in rows if r["scene"] == s and r["stepper"] == "verlet")
        if math.isfinite(r["verlet_linear_limit"]):
            ax.plot([r["verlet_linear_limit"] / r["t_c"]] * 2, [i - 0.4, i + 0.4], "k-", lw=2)
    ax.set_yticks(range(len(scenes)))
    ax.set_yticklabels(scenes)
    ax.set_xscale("log")
    ax.set_xlabel("largest stable dt / t_c (bar: to the first unstable dt; black: linear Verlet limit)")
    ax.legend(fontsize=8, ncol=3)
    ax.invert_yaxis()
    fig.tight_layout()
    fig.savefig(path, dpi=110)


if __name__ == "__main__":
    main()
