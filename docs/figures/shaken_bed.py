#!/usr/bin/python3
"""The shaken bed's segregation figure (docs/shaken_bed.png) from a run of
assets/shaken_bed.toml:
    ./build/src/granmix run assets/shaken_bed.toml -o shaken_bed.h5
    /usr/bin/python3 docs/figures/shaken_bed.py shaken_bed.h5 docs/shaken_bed.png
Left: each species' mean height above the plate, <z - z_b>_a, with its
spread (one standard deviation) shaded; middle: their ratio; right: the
number densities n_a(z) over the run's second half."""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

source, target = sys.argv[1], sys.argv[2]
with h5py.File(source, "r") as f:
    obs = f["/observables"]
    tau = obs["mean_height/time"][...]
    mean = obs["mean_height/value"][...]
    spread = obs["height_spread/value"][...]
    ratio = obs["height_ratio/value"][...]
    z = f["/analysis/profiles/z"][...]
    density = f["/analysis/profiles/density"][...]
    names = [n.decode() if isinstance(n, bytes) else str(n) for n in f["/granmix/species_names"][...]] \
        if "/granmix/species_names" in f else ["A", "B"]

fig, ax = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
for a, name in enumerate(names):
    line, = ax[0].plot(tau, mean[:, a], lw=1, label=name)
    ax[0].fill_between(tau, mean[:, a] - spread[:, a], mean[:, a] + spread[:, a], color=line.get_color(), alpha=0.2)
    ax[2].plot(density[:, a], z, label=name)
ax[0].set_xlabel(r"$\tau$")
ax[0].set_ylabel(r"$\langle z - z_b \rangle_a$ (shaded: $\pm$ spread)")
ax[0].legend()
ax[1].plot(tau, ratio, lw=1, color="k")
late = tau >= 0.5 * tau[-1]
ax[1].axhline(np.nanmean(ratio[late]), color="k", ls=":", lw=1)
ax[1].set_xlabel(r"$\tau$")
ax[1].set_ylabel(rf"$\langle z - z_b\rangle_{{{names[0]}}} / \langle z - z_b\rangle_{{{names[1]}}}$")
ax[1].set_title(f"second half: {np.nanmean(ratio[late]):.3f}")
ax[2].set_xlabel(r"$n_a(z)$ (second half)")
ax[2].set_ylabel(r"$z$")
ax[2].legend()
fig.savefig(target, dpi=110)
