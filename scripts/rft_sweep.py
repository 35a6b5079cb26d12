#!/usr/bin/python3
"""RFT sweeps: speed and wave efficiency against A/lambda and against f, for
both bodies and both models (forward thrust-drag balance, 3-DOF). Prints the
tables and writes rft_sweep.png into OUT_DIR.

usage: /usr/bin/python3 scripts/rft_sweep.py [OUT_DIR]   (default runs/rft_sweep)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sandfish_tools as sf  # noqa: E402


def run(body, model, a, f, out):
    d = os.path.join(out, f"{body}_{model}_{a:.3f}_{f:g}")
    sets = [f"rft.model={model}", f"swimmer.a_over_lambda={a}", f"swimmer.frequency={f}"]
    return sf.run(f"scenes/rft_{body}.yaml", d, sets=sets).summary["rft"]


def main(out):
    os.makedirs(out, exist_ok=True)
    amps = [0.05, 0.1, 0.15, 0.2, 0.22, 0.25, 0.3, 0.35, 0.4, 0.5]
    freqs = [0.5, 1, 2, 4, 8, 16]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    print("speed (m/s) and wave efficiency against A/lambda at f = 4 Hz")
    print(f"{'A/lambda':>9} " + " ".join(f"{b + '/' + m:>22}" for b in ("uniform", "tapered") for m in ("forward", "3dof")))
    table = {}
    for b in ("uniform", "tapered"):
        for m in ("forward", "3dof"):
            table[(b, m)] = [run(b, m, a, 4, out) for a in amps]
            ax[0].plot(amps, [r["wave_efficiency"] for r in table[(b, m)]], "o-", label=f"{b}, {m}")
    for i, a in enumerate(amps):
        print(f"{a:9.3f} " + " ".join(f"{table[k][i]['speed_m_s']:10.4f} ({table[k][i]['wave_efficiency']:.3f})   " for k in table))
    print("\nspeed (m/s) against f at A/lambda = 0.22 (3dof)")
    for b in ("uniform", "tapered"):
        rs = [run(b, "3dof", 0.22, f, out) for f in freqs]
        print(f"{b:>8}: " + "  ".join(f"{f:g} Hz {r['speed_m_s']:.4f}" for f, r in zip(freqs, rs)))
        ax[1].plot(freqs, [r["speed_m_s"] for r in rs], "o-", label=b)
    ax[0].set_xlabel("A/λ")
    ax[0].set_ylabel("wave efficiency v/(fλ)")
    ax[0].legend()
    ax[1].set_xlabel("f (Hz)")
    ax[1].set_ylabel("speed (m/s)")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(os.path.join(out, "rft_sweep.png"), dpi=120)
    print(f"\nplot: {out}/rft_sweep.png")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else os.path.join(sf.ROOT, "runs", "rft_sweep"))
