#!/usr/bin/python3
"""Plot a sandfish run folder: energies against time (energies.png) and, for a
bed, pressure and volume fraction against depth (bed_profile.png).

usage: /usr/bin/python3 scripts/plot_run.py RUN_DIR
"""
import json
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main(run_dir):
    h5 = os.path.join(run_dir, "run.h5")
    if not os.path.exists(h5):
        sys.exit(f"{h5}: not found (an unfinished run leaves run.h5.partial)")
    with h5py.File(h5, "r") as f:
        obs = f["observables"]
        fig, ax = plt.subplots(2, 1, figsize=(7, 6), sharex=True)
        for name in ("kinetic_energy", "elastic_energy", "rotational_energy"):
            if name in obs:
                ax[0].semilogy(obs[name]["time"][:], obs[name]["value"][:] + 1e-30, label=name)
        ax[0].set_ylabel("energy (J)")
        if len(ax[0].get_lines()) > 1:
            ax[0].legend()
        ax[1].semilogy(obs["max_speed/time"][:], obs["max_speed/value"][:] + 1e-30)
        ax[1].set_ylabel("fastest grain (m/s)")
        ax[1].set_xlabel("time (s)")
        fig.tight_layout()
        for ext, kw in ((".png", {"dpi": 200}), (".pdf", {})):
            fig.savefig(os.path.join(run_dir, "energies" + ext), **kw)
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    bed = summary.get("bed")
    if bed and bed.get("depth_m"):
        fig, ax = plt.subplots(1, 2, figsize=(8, 4), sharey=True)
        d = [100 * x for x in bed["depth_m"]]
        ax[0].plot(bed["pressure_pa"], d, "o-", label="pressure −tr σ/3")
        ax[0].plot(bed["sigma_zz_pa"], d, "s-", label="σ_zz")
        phi = bed["volume_fraction_interior"]
        hydro = [phi * 2470 * 9.81 * x for x in bed["depth_m"]]
        ax[0].plot(hydro, d, "k--", label="φρg·depth")
        ax[0].set_xlabel("stress (Pa)")
        ax[0].set_ylabel("depth (cm)")
        ax[0].invert_yaxis()
        ax[0].legend()
        ax[1].plot(bed["volume_fraction_profile"], d, "o-")
        ax[1].set_xlabel("volume fraction")
        fig.suptitle(f"{bed['grains']} grains, interior φ = {phi:.3f}, Z = {bed['coordination']:.2f}")
        fig.tight_layout()
        for ext, kw in ((".png", {"dpi": 200}), (".pdf", {})):
            fig.savefig(os.path.join(run_dir, "bed_profile" + ext), **kw)
    print(f"plots written to {run_dir}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
