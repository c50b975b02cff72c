#!/usr/bin/python3
"""T_rot/T_tr of the rough homogeneous cooling state against e, for beta = 0
and beta = 1, measured by `granmix run` beside the Maxwellian theory of
Huthmann & Zippelius, PRE 56, R6275 (1997) and Luding, Huthmann, McNamara &
Zippelius, PRE 58, 3416 (1998) (the formula of
theory::rough_hcs_rotation_ratio).

  /usr/bin/python3 docs/figures/rough-hcs/rough_hcs.py run  GRANMIX RUNDIR
      runs granmix on docs/figures/rough-hcs/hcs.toml at every (e, beta),
      each run long enough for its window (below), into RUNDIR/e<e>_b<beta>.h5
  /usr/bin/python3 docs/figures/rough-hcs/rough_hcs.py plot RUNDIR OUTDIR
      reads the run files, writes OUTDIR/rough_hcs_ratio.png and .csv

The window of each run, in collisions per particle c after the elastic
relaxation: the Maxwellian equations in c,
  dT_tr/dc = -(4/3)(A T_tr - B T_rot),  dT_rot/dc = (4/3)(B T_tr - C T_rot)
(the rates of rough_theory.hpp divided by the Enskog collision frequency
4 sqrt(pi) n sigma^2 g sqrt(T_tr/m)), integrated from T_rot = T_tr, give the
c at which the ratio is within 0.1% of its HCS value; the window starts
there (at least 10) and the run lasts 66 collisions per particle more. The
samples are even in time while the collision rate falls as 1/t, so the
samples of the window are cut into 6 blocks of equal numbers of consecutive
samples; the error bar is the standard error over the blocks.
"""
import math
import os
import subprocess
import sys

Q = 0.4  # I = q m (sigma/2)^2, solid spheres (hcs.toml)
N_DENSITY = 0.02
ES = [0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 1.0]
BETAS = [0.0, 1.0]
WINDOW, BLOCKS = 60.0, 6
HERE = os.path.dirname(os.path.abspath(__file__))


def coefficients(e, beta, q=Q):
    eta = q * (1 + beta) / (2 * (1 + q))
    return (1 - e * e) / 4 + eta * (1 - eta), eta * eta / q, eta / q * (1 - eta / q)


def theory_ratio(e, beta, q=Q):
    a, b, c = coefficients(e, beta, q)
    return ((a - c) + math.sqrt((a - c) ** 2 + 4 * b * b)) / (2 * b)


def nu0():
    phi = math.pi * N_DENSITY / 6
    g = (1 - phi / 2) / (1 - phi) ** 3
    return 4 * math.sqrt(math.pi) * N_DENSITY * g


def window_and_time(e, beta):
    """(c_start, t_end): the window's start in collisions per particle and
    the run time that reaches c_start + WINDOW (+10%), from the equations above."""
    a, b, c = coefficients(e, beta)
    r_hcs = theory_ratio(e, beta)
    tr, rot, cc, t, h = 1.0, 1.0, 0.0, 0.0, 0.01
    start = None
    while True:
        if start is None and cc >= 10 and abs(rot / tr / r_hcs - 1) < 1e-3:
            start = cc
        if start is not None and cc >= start + 1.1 * WINDOW:
            return start, t
        dtr = -(4 / 3) * (a * tr - b * rot)
        drot = (4 / 3) * (b * tr - c * rot)
        t += h / (nu0() * math.sqrt(tr))
        tr, rot, cc = tr + h * dtr, rot + h * drot, cc + h


def name(e, beta):
    return f"e{e:g}_b{beta:g}.h5"


def run(granmix, rundir):
    os.makedirs(rundir, exist_ok=True)
    for beta in BETAS:
        for e in ES:
            _, t_end = window_and_time(e, beta)
            cmd = [granmix, "run", os.path.join(HERE, "hcs.toml"), "-o", os.path.join(rundir, name(e, beta)),
                   "--quiet", "--set", f"collisions.restitution={e}",
                   "--set", f"collisions.tangential_restitution={beta}",
                   "--set", f"run.time={t_end:.6g}", "--set", f"run.sample_interval={t_end / 2000:.6g}"]
            print(" ".join(cmd), flush=True)
            subprocess.run(cmd, check=True)


def measure(path, e, beta):
    import h5py
    import numpy as np
    with h5py.File(path, "r") as f:
        n = int(f["granmix"].attrs["particles"])
        t = f["observables/collisions/time"][:]
        coll = f["observables/collisions/value"][:].astype(float)
        ratio = f["observables/rotational_temperature_ratio/value"][:, 0]
    start, _ = window_and_time(e, beta)
    c = 2 * (coll - coll[t >= 0][0]) / n
    # every sample from the window's start on is in the HCS; the samples are
    # even in time, so late ones lie many collisions apart: equal numbers of
    # consecutive samples form the blocks
    series = ratio[(t >= 0) & (c >= start)]
    means = np.array([b.mean() for b in np.array_split(series, BLOCKS)])
    return means.mean(), means.std(ddof=1) / math.sqrt(BLOCKS), start


def plot(rundir, outdir):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    os.makedirs(outdir, exist_ok=True)
    rows = []
    fig, ax = plt.subplots(figsize=(6, 4.2))
    es_fine = np.linspace(0.45, 1.0, 200)
    for beta, colour in zip(BETAS, ["tab:blue", "tab:red"]):
        ax.plot(es_fine, [theory_ratio(e, beta) for e in es_fine], color=colour, lw=1.2,
                label=f"Maxwellian theory, β = {beta:g}")
        m, s = [], []
        for e in ES:
            mean, err, start = measure(os.path.join(rundir, name(e, beta)), e, beta)
            rows.append((e, beta, mean, err, theory_ratio(e, beta), start))
            m.append(mean)
            s.append(err)
        ax.errorbar(ES, m, yerr=s, fmt="o", color=colour, ms=4, capsize=2, label=f"granmix run, β = {beta:g}")
    ax.set_xlabel("normal restitution e")
    ax.set_ylabel("T_rot / T_tr in the homogeneous cooling state")
    ax.set_title("Rough spheres, q = 0.4, n = 0.02, N = 4000", fontsize=10)
    ax.legend(fontsize=8, frameon=False)
    fig.tight_layout()
    fig.savefig(os.path.join(outdir, "rough_hcs_ratio.png"), dpi=150)
    with open(os.path.join(outdir, "rough_hcs_ratio.csv"), "w") as out:
        out.write("e,beta,measured,std_error,theory_maxwellian,window_start_collisions_per_particle\n")
        for r in rows:
            out.write(",".join(f"{x:.6g}" for x in r) + "\n")
    for r in rows:
        print(f"e = {r[0]:<5g} beta = {r[1]:g}: {r[2]:.4f} +- {r[3]:.4f}, theory {r[4]:.4f} ({100 * (r[2] / r[4] - 1):+.1f}%)")


if __name__ == "__main__":
    if len(sys.argv) == 4 and sys.argv[1] == "run":
        run(sys.argv[2], sys.argv[3])
    elif len(sys.argv) == 4 and sys.argv[1] == "plot":
        plot(sys.argv[2], sys.argv[3])
    else:
        sys.exit(__doc__)
