#!/usr/bin/python3
"""Plot a granmix run's file with h5py and matplotlib alone (Debian 12:
python3-h5py, python3-matplotlib), reading nothing but the file itself:
E(tau)/E(0), the temperature ratio of the first two species, and the
normalised velocity autocorrelation A_a(tau_w, tau_w + lag) of each species
at each waiting time. docs/file-format.md documents every dataset used.

    /usr/bin/python3 docs/examples/plot_run.py RUN.h5 [OUT.png]

The test suite runs it on a small run (tests/CMakeLists.txt, example_plot_run).
docs/examples/plot_run.png is its output for

    granmix run assets/quick.toml -o quick.h5 --set system.particles=5000
"""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt


def text(value):
    """An HDF5 string attribute or element as str (h5py gives bytes or str)."""
    return value.decode() if isinstance(value, bytes) else str(value)


def main(run_file, out_png):
    with h5py.File(run_file, "r") as f:
        obs = f["/observables"]
        tau = obs["kinetic_energy_total/time"][:]
        energy = obs["kinetic_energy_total/value"][:]
        time_unit = text(obs["kinetic_energy_total/time"].attrs["unit"])
        names = [text(n) for n in obs["temperature/value"].attrs["species"]]
        ratio = obs["temperature_ratio/value"][:]
        vacf = f["/analysis/vacf"]
        waiting = vacf["waiting_times"][:]
        lag = vacf["lag"][:]
        normalized = vacf["normalized"][:]  # [waiting time][lag][species]
        complete = int(f["/granmix"].attrs["completed"]) == 1

    e0 = energy[tau <= 0][-1]  # E at tau = 0, the start of the inelastic phase
    fig, (a, b, c) = plt.subplots(1, 3, figsize=(12, 3.6), constrained_layout=True)
    inelastic = tau >= 0
    a.semilogy(tau[inelastic], energy[inelastic] / e0)
    a.set_xlabel(f"tau ({time_unit})")
    a.set_ylabel("E(tau) / E(0)")
    a.set_title("kinetic energy")

    if len(names) >= 2:
        b.plot(tau[inelastic], ratio[inelastic])
        b.set_ylabel(f"T_{names[0]} / T_{names[1]}")
    b.set_xlabel(f"tau ({time_unit})")
    b.set_title("temperature ratio")

    for w, tw in enumerate(waiting):
        for s, name in enumerate(names):
            c.plot(lag, normalized[w, :, s], label=f"{name}, tau_w = {tw:g}")
    decayed = [next((k for k, a in enumerate(normalized[w, :, s]) if a < 0.1), len(lag) - 1)
               for w in range(len(waiting)) for s in range(len(names))]
    if decayed and len(lag) > 1:  # show the decay, not the long tail of noise about 0
        c.set_xlim(0, lag[min(len(lag) - 1, 3 * max(decayed))])
    c.set_xlabel(f"lag tau - tau_w ({time_unit})")
    c.set_ylabel("A(tau_w, tau_w + lag)")
    c.set_title("velocity autocorrelation")
    if len(waiting):
        c.legend(fontsize="small")
    if not complete:
        fig.suptitle(f"{run_file}: saved part way (incomplete)")
    fig.savefig(out_png, dpi=100)
    print(f"{out_png}: {len(tau)} samples, {len(waiting)} waiting times, species {', '.join(names)}")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2] if len(sys.argv) == 3 else "plot_run.png")
