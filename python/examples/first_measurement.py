"""README "Python package": a first measurement (two seeds at two agitation strengths of the
liquid scene, their ensembles and the Arrhenius fit). Run from the repository's top folder:
PYTHONPATH=python /usr/bin/python3 python/examples/first_measurement.py"""
import granudiff
steps = 20000
T, D, D_error = [], [], []
for Gamma in (3.0, 6.0):  # two agitation strengths, so two temperatures
    runs = [granudiff.run("studies/scenes/liquid.toml", out=f"liquid-G{Gamma}-s{seed}.h5",
                          set={"agitation.Gamma": Gamma, "run.seed": seed, "run.steps": steps})
            for seed in (1, 2)]
    e = granudiff.ensemble(runs)  # mean over the seeds, errors from their spread
    print(f"Gamma = {Gamma}: T = {e.T:.4f} +- {e.T_error:.4f}, D = {e.D:.4f} +- {e.D_error:.4f}")
    T.append(e.T); D.append(e.D); D_error.append(e.D_error)
b = granudiff.arrhenius(T, D, D_error)  # ln(D / sqrt(T)) = a - Delta / T, Eq. dxib
print(f"Delta = {b['Delta']:.3f} +- {b['Delta_error']:.3f}")
