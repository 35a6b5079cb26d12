#!/usr/bin/python3
"""The paper-scale swim runs beside the paper's numbers (Ding et al. 2012),
as a Markdown table.

    /usr/bin/python3 scripts/compare_paper.py [UNIFORM_RUN] [TAPERED_RUN]

Defaults: runs/swim_uniform and runs/swim_tapered (scenes/swim_*.yaml).
"""
import json
import os
import sys


def load(d):
    with open(os.path.join(d, "summary.json")) as f:
        return json.load(f)


def opt(s, key, form="{:.1e}"):
    """A value that runs of older versions may lack."""
    return form.format(s[key]) if key in s else "(not in this run)"


def body_residual(s):
    """Runs before the whole-run balance called the body's energy_balance_residual."""
    return s.get("body_energy_balance_residual", s["energy_balance_residual"])


def whole_residual(s):
    return opt(s, "energy_balance_residual") if "body_energy_balance_residual" in s \
        else "(not in this run)"


def main():
    ud = sys.argv[1] if len(sys.argv) > 1 else "runs/swim_uniform"
    td = sys.argv[2] if len(sys.argv) > 2 else "runs/swim_tapered"
    U, T = load(ud), load(td)
    u, t = U["swim"], T["swim"]
    rows = [
        ("mean forward speed (m/s)", f"{u['mean_forward_speed_m_s']:.3f}",
         f"{t['mean_forward_speed_m_s']:.3f}", "–"),
        ("wave efficiency η", f"{u['wave_efficiency']:.3f}", f"{t['wave_efficiency']:.3f}", "–"),
        ("tapered speed / uniform speed",
         f"{t['mean_forward_speed_m_s'] / u['mean_forward_speed_m_s']:.3f}", "", "≈ 1.2"),
        ("forward-speed oscillation, peak-to-peak / mean",
         f"{u['speed_oscillation_p2p_over_mean']:.2f}",
         f"{t['speed_oscillation_p2p_over_mean']:.2f}", "≈ 0.6"),
        ("its dominant frequency / f", f"{u['speed_oscillation_dominant_frequency_over_f']}",
         f"{t['speed_oscillation_dominant_frequency_over_f']}", "2"),
        ("max yaw excursion (deg)", f"{u['max_yaw_deg']:.1f}", f"{t['max_yaw_deg']:.1f}", "≈ 9"),
        ("head share of the power to the medium", f"{u['head_power_share']:.2f}",
         f"{t['head_power_share']:.2f}", "≈ 0.3"),
        ("mean head drag (N)", f"{u['mean_head_drag_n']:.3f}", f"{t['mean_head_drag_n']:.3f}",
         "–"),
        ("mean actuator power (W)", f"{u['mean_actuator_power_w']:.3f}",
         f"{t['mean_actuator_power_w']:.3f}", "–"),
        ("tapered power / uniform power",
         f"{t['mean_actuator_power_w'] / u['mean_actuator_power_w']:.3f}", "", "≈ 0.8"),
        ("work per cycle (J)", f"{u['work_per_cycle_j']:.3f}", f"{t['work_per_cycle_j']:.3f}",
         "0.39 / 0.32"),
        ("power to the medium vs actuator power (relative difference)",
         f"{u['power_relative_difference']:.1e}", f"{t['power_relative_difference']:.1e}", "–"),
        ("cost of transport P/(m v) (J kg⁻¹ m⁻¹)", f"{u['cost_of_transport_j_per_kg_m']:.0f}",
         f"{t['cost_of_transport_j_per_kg_m']:.0f}", "–"),
        ("cost of transport P/(m g v)", f"{u['cost_of_transport_dimensionless']:.1f}",
         f"{t['cost_of_transport_dimensionless']:.1f}", "–"),
        ("body energy balance residual", f"{body_residual(u):.1e}", f"{body_residual(t):.1e}",
         "–"),
        ("whole-run energy balance residual (body and grains)", whole_residual(u),
         whole_residual(t), "–"),
        ("share of the actuator work dissipated in the contacts",
         opt(u, "dissipated_share_of_actuator_work", "{:.3f}"),
         opt(t, "dissipated_share_of_actuator_work", "{:.3f}"), "–"),
        ("momentum balance residual", opt(u, "momentum_balance_residual"),
         opt(t, "momentum_balance_residual"), "–"),
        ("largest body overlap / grain diameter", f"{u['max_body_overlap_over_diameter']:.4f}",
         f"{t['max_body_overlap_over_diameter']:.4f}", "–"),
        ("wall time (min, 2 threads)", f"{U['performance']['wall_s'] / 60:.0f}",
         f"{T['performance']['wall_s'] / 60:.0f}", "–"),
    ]
    print("| quantity | uniform | tapered | paper |")
    print("|---|---:|---:|---:|")
    for r in rows:
        print("| " + " | ".join(r) + " |")


if __name__ == "__main__":
    main()
