#!/usr/bin/python3
"""RFT sweeps: speed and wave efficiency against A/lambda and against f, for
both bodies and both models (forward thrust-drag balance, 3-DOF), and the
wave efficiency against f with rate laws on the body's long faces and on the
head's end cap (docs/rft.md, 'A rate law'), through the study
scenes/studies/rft_sweep.yaml (`sandfish study`). Prints the tables and
writes rft_sweep.png into the study folder.

usage: /usr/bin/python3 scripts/rft_sweep.py [OUT_DIR]   (default runs/studies/rft_sweep)
"""
import os
import subprocess
import sys

import h5py
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402


def stage(f, name):
    pts = f[f"stages/{name}/points"]
    params = {k: [sf.text(v) for v in pts.attrs[k]] for k in pts.attrs if k != "labels"}
    sc = f[f"stages/{name}/scalars"]
    return params, {k: sc[f"rft.{k}/mean"][()] for k in ("speed_m_s", "wave_efficiency")}


def rate_table(f):
    """Wave efficiency against f for every pair of body and head rates, and
    its change from 1 and from the lowest frequency to 4 Hz (the DEM's
    frequency sweep spans 0.5-4 Hz)."""
    p, v = stage(f, "rate")
    keys = ("swimmer.body", "rft.model", "swimmer.frequency", "rft.body_law.rate",
            "rft.head_law.rate")
    idx = {tuple(p[k][i] if j < 2 else float(p[k][i]) for j, k in enumerate(keys)): i
           for i in range(len(p["swimmer.body"]))}
    freqs = sorted(set(float(x) for x in p["swimmer.frequency"]))
    body_rates = sorted(set(float(x) for x in p["rft.body_law.rate"]))
    head_rates = sorted(set(float(x) for x in p["rft.head_law.rate"]))
    print("\nwave efficiency against f at A/lambda = 0.22 with rate laws (s/m; the laws "
          "hold as given at 0.1 m/s)")
    print(f"{'body':>8} {'model':>8} {'c_body':>6} {'c_head':>6} "
          + " ".join(f"{x:>6g} Hz" for x in freqs) + f"   1->4 Hz {freqs[0]:g}->4 Hz")
    for b in ("uniform", "tapered"):
        for m in ("forward", "3dof"):
            for cb in body_rates:
                for ch in head_rates:
                    e = [v["wave_efficiency"][idx[(b, m, x, cb, ch)]] for x in freqs]
                    e1, e4 = e[freqs.index(1.0)], e[freqs.index(4.0)]
                    print(f"{b:>8} {m:>8} {cb:6g} {ch:6g} " + " ".join(f"{x:9.4f}" for x in e)
                          + f"   {100 * (e4 / e1 - 1):+6.1f} %  {100 * (e4 / e[0] - 1):+6.1f} %")


def main(out):
    study = os.path.join(sf.ROOT, "scenes/studies/rft_sweep.yaml")
    subprocess.run([sf.exe(), "study", study, "-o", out, "-q", "--no-plots"], check=True)
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    with h5py.File(os.path.join(out, "study.h5"), "r") as f:
        p, v = stage(f, "amplitude")
        amps = sorted(set(float(a) for a in p["swimmer.a_over_lambda"]))
        print("speed (m/s) and wave efficiency against A/lambda at f = 4 Hz")
        cols = [(b, m) for b in ("uniform", "tapered") for m in ("forward", "3dof")]
        print(f"{'A/lambda':>9} " + " ".join(f"{b + '/' + m:>22}" for b, m in cols))
        idx = {}
        for i in range(len(p["swimmer.body"])):
            idx[(p["swimmer.body"][i], p["rft.model"][i], float(p["swimmer.a_over_lambda"][i]))] = i
        for b, m in cols:
            ax[0].plot(amps, [v["wave_efficiency"][idx[(b, m, a)]] for a in amps], "o-",
                       label=f"{b}, {m}")
        for a in amps:
            print(f"{a:9.3f} " + " ".join(
                f"{v['speed_m_s'][idx[(b, m, a)]]:10.4f} ({v['wave_efficiency'][idx[(b, m, a)]]:.3f})   "
                for b, m in cols))
        p, v = stage(f, "frequency")
        print("\nspeed (m/s) against f at A/lambda = 0.22 (3dof)")
        for b in ("uniform", "tapered"):
            sel = [i for i in range(len(p["swimmer.body"])) if p["swimmer.body"][i] == b]
            fr = np.array([float(p["swimmer.frequency"][i]) for i in sel])
            sp = np.array([v["speed_m_s"][i] for i in sel])
            print(f"{b:>8}: " + "  ".join(f"{x:g} Hz {y:.4f}" for x, y in zip(fr, sp)))
            ax[1].plot(fr, sp, "o-", label=b)
        rate_table(f)
    ax[0].set_xlabel("A/λ")
    ax[0].set_ylabel("wave efficiency v/(fλ)")
    ax[0].legend()
    ax[1].set_xlabel("f (Hz)")
    ax[1].set_ylabel("speed (m/s)")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rft_sweep.png"), dpi=200)
    print(f"\nplot: {out}/rft_sweep.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(sf.ROOT, "runs", "studies", "rft_sweep"))
