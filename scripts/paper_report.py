#!/usr/bin/python3
"""The paper reproduced: docs/paper.md from the study scenes/studies/paper.yaml.

    /usr/bin/python3 scripts/paper_report.py [STUDY_FOLDER] [--out docs/paper.md]
        [--figures docs/img/paper] [--causes docs/paper-causes.yaml]
        [--beds runs/studies/paper_beds]

Writes --out, the same rows with their numbers beside it as JSON (docs/paper.json:
id -> item, quantity, paper, ours, mean, half_95, n, verdict) and the figures.

STUDY_FOLDER defaults to runs/studies/paper (`sandfish study
scenes/studies/paper.yaml`). It may be unfinished: every item says how many
of its runs have finished, and an item with none says so instead of a
number. For each item of Ding et al. 2012 (Figs. 2-12, Tables 2 and 3) it
writes the paper's statement or number, ours as mean +/- 95 % interval over
the beds (Student t, n - 1 degrees of freedom; n is given), the verdict and
a figure in docs/img/paper/.

Verdicts (docs/paper.md says the same):
  within       the paper's value, read as a range, meets our interval
  outside      it does not; the cause (from --causes, keyed by the row's id)
               follows the table, or "not yet explained"
  unresolved   a qualitative claim (a sign, a difference) that our interval
               neither confirms nor rules out
  one bed      a single run without an interval: the number, not judged
  not run      none of the runs behind the row has finished
Rows that test a cause rather than a paper value (the denser beds against
the natural, paired by bed) say "denser: larger", "denser: smaller" or "no
change resolved". --beds adds the square rod at both packings from the
study of scenes/studies/paper_beds.yaml.
A paper value given as "about x" (or read from a figure) is read as
x +/- 10 %; a stated range is used as given; Table 2's fitted constants are
read as x +/- 0.005 (their last digit).
"""
import argparse
import json
import os
import re
import sys

import h5py
import matplotlib
import numpy as np
from scipy import stats

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import drag_experiments as drag  # noqa: E402
import plot_study  # noqa: E402  (interval: the study figures' mean and t interval)
import plot_swim  # noqa: E402

ABOUT = 0.10  # "about x" is read as x (1 +/- ABOUT)
# Scene defaults of the keys the items select on (docs/scene-reference.md),
# for runs not yet finished whose scene leaves them out.
DEFAULTS = {"swimmer.incline_deg": 0}


# ---------------------------------------------------------------- statistics

class Est:
    """A mean with its 95 % interval (Student t) over n values."""

    def __init__(self, values):
        v = np.asarray([x for x in values if x is not None and np.isfinite(x)], float)
        self.values = v
        self.n = len(v)
        self.mean = self.sd = self.half = float("nan")
        if self.n:
            m, sd, _, hi = plot_study.interval(v)
            self.mean, self.sd = float(m), float(sd)
            self.half = float(hi - m) if self.n >= 2 else float("nan")

    @property
    def lo(self):
        return self.mean - self.half

    @property
    def hi(self):
        return self.mean + self.half

    @classmethod
    def of(cls, mean, half, n):
        e = cls([])
        e.mean, e.half, e.n = float(mean), float(half), int(n)
        return e

    def text(self, form="{:.3g}", scale=1.0):
        if self.n == 0 or not np.isfinite(self.mean):
            return "—"
        m = form.format(scale * self.mean)
        if not np.isfinite(self.half):
            return f"{m} (n = 1)"
        h = form.replace('+', '').format(scale * self.half)
        if self.half > 0 and not any(c in "123456789" for c in h.split(" ")[0]):
            # An interval narrower than the format's last digit: one significant figure.
            h = re.sub(r"\{:[^}]*\}", "{:.1g}", form).format(scale * self.half)
        return f"{m} ± {h} (n = {self.n})"


def welch(a, b):
    """mean(a) - mean(b) with its 95 % interval (Welch), as an Est."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    if len(a) < 2 or len(b) < 2:
        return Est.of(a.mean() - b.mean() if len(a) and len(b) else np.nan, np.nan,
                      min(len(a), len(b)))
    va, vb = a.var(ddof=1) / len(a), b.var(ddof=1) / len(b)
    dof = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return Est.of(a.mean() - b.mean(), stats.t.ppf(0.975, dof) * np.sqrt(va + vb),
                  min(len(a), len(b)))


def origin_fit(x, y):
    """Least squares y = k x through the origin: k with its 95 % interval (t, n - 1)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    k = float((x * y).sum() / (x * x).sum())
    n = len(x)
    if n < 2:
        return Est.of(k, np.nan, n)
    se = np.sqrt(((y - k * x) ** 2).sum() / (n - 1) / (x * x).sum())
    return Est.of(k, stats.t.ppf(0.975, n - 1) * se, n)


def line_fit(x, y):
    """Least squares y = a + b x: the slope b with its 95 % interval (t, n - 2)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    n = len(x)
    if n < 3:
        return Est.of(np.polyfit(x, y, 1)[0] if n == 2 else np.nan, np.nan, n)
    r = stats.linregress(x, y)
    return Est.of(r.slope, stats.t.ppf(0.975, n - 2) * r.stderr, n)


def vertex(x, y):
    """The maximum of y(x): the vertex of the parabola through the highest
    sample and its two neighbours (the sample itself at an end)."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    o = np.argsort(x)
    x, y = x[o], y[o]
    i = int(np.argmax(y))
    if i == 0 or i == len(x) - 1:
        return float(x[i])
    a, b, _ = np.polyfit(x[i - 1:i + 2], y[i - 1:i + 2], 2)
    return float(-b / (2 * a)) if a < 0 else float(x[i])


def local_minima(s, y):
    """Positions of the smallest y in each half of the body, away from the ends (s in (0.05, 0.95))."""
    s, y = np.asarray(s), np.asarray(y)
    out = []
    for lo, hi in ((0.05, 0.5), (0.5, 0.95)):
        m = (s > lo) & (s < hi)
        out.append(float(s[m][np.argmin(y[m])]))
    return out


def y_rms_slope(a):
    """d y_RMS / d(s/L) along the body of an analysed swim (least squares; s from the tail)."""
    return np.polyfit(a["prof"]["s_segment"], a["prof"]["y_rms_m"], 1)[0]


# ------------------------------------------------------------------ verdicts

def about(x):
    return (x * (1 - ABOUT), x * (1 + ABOUT)) if x >= 0 else (x * (1 + ABOUT), x * (1 - ABOUT))


def judge_range(e, lo, hi):
    """Our estimate against the paper's range [lo, hi]."""
    if e.n == 0:
        return "not run"
    if not np.isfinite(e.half):
        return "one bed"
    return "within" if e.hi >= lo and e.lo <= hi else "outside"


def judge_sign(e, positive=True):
    """A claim that a quantity is > 0 (positive) or < 0."""
    if e.n == 0:
        return "not run"
    if not np.isfinite(e.half):
        return "one bed"
    if e.lo > 0:
        return "within" if positive else "outside"
    if e.hi < 0:
        return "outside" if positive else "within"
    return "unresolved"


def judge_denser(e):
    """A cause test's dense / natural - 1: which way the denser beds move it."""
    s = judge_sign(e)
    return {"within": "denser: larger", "outside": "denser: smaller",
            "unresolved": "no change resolved"}.get(s, s)


def judge_at_most(e, x):
    """A claim that a quantity is not above x: outside only if the whole interval is."""
    if e.n == 0:
        return "not run"
    if not np.isfinite(e.half):
        return "one bed"
    return "outside" if e.lo > x else "within"


def judge_at_least(e, x):
    """A claim that a quantity is not below x: outside only if the whole interval is."""
    if e.n == 0:
        return "not run"
    if not np.isfinite(e.half):
        return "one bed"
    return "outside" if e.hi < x else "within"


def judge_zero(e):
    """A claim of no significant difference: the interval holds 0."""
    if e.n == 0:
        return "not run"
    if not np.isfinite(e.half):
        return "one bed"
    return "within" if e.lo <= 0 <= e.hi else "outside"


# --------------------------------------------------------------------- study

def same(text, value):
    try:
        return abs(float(text) - float(value)) <= 1e-12 * max(1.0, abs(float(value)))
    except (TypeError, ValueError):
        return str(text) == str(value)


def dig(d, path):
    for k in path.split("."):
        if not isinstance(d, dict) or k not in d:
            return None
        d = d[k]
    return d


class Study:
    def __init__(self, folder):
        path = os.path.join(folder, "plan.json")
        if not os.path.exists(path):
            sys.exit(f"{path}: not found; run the study first (it writes plan.json as it "
                     "starts, and resumes): build/sandfish study scenes/studies/paper.yaml")
        with open(path) as f:
            self.plan = json.load(f)
        self.folder = folder
        self.runs = []
        for r in self.plan["runs"]:
            s = os.path.join(r["dir"], "summary.json")
            done = os.path.exists(s) and not os.path.exists(os.path.join(r["dir"], "run.h5.partial"))
            r = dict(r, summary=json.load(open(s)) if done else None)
            self.runs.append(r)
        self._analysed = {}

    def scene(self, r):
        """The scene the run runs (its scene.yaml, which the study writes for every run)."""
        if "scene" not in r:
            import yaml
            path = os.path.join(r["dir"], "scene.yaml")
            r["scene"] = yaml.safe_load(open(path)) if os.path.exists(path) else {}
        return r["scene"]

    def select(self, stage, **where):
        """The runs of a stage whose scene has the given values (keys with '.'
        given as '__'): a key the stage varies or one its scene sets."""
        out = []
        for r in self.runs:
            if r["stage"] != stage:
                continue
            if all(same(self.value(r, k.replace("__", ".")), v) for k, v in where.items()):
                out.append(r)
        return out

    def value(self, r, key):
        """A scene key's value in a run: varied by the stage, set in its scene,
        in its finished summary (with the defaults), or the default."""
        for v in (r["parameters"].get(key), dig(self.scene(r), key),
                  dig(r["summary"], "scene." + key) if r["summary"] else None):
            if v is not None:
                return v
        return DEFAULTS.get(key)

    @staticmethod
    def done(runs):
        return [r for r in runs if r["summary"] is not None]

    def values(self, runs, path):
        return {r.get("seed"): dig(r["summary"], path) for r in self.done(runs)
                if dig(r["summary"], path) is not None}

    def analysed(self, r):
        """plot_swim.analyse of a finished swim with run.h5 (cached), else None."""
        d = r["dir"]
        if d not in self._analysed:
            ok = r["summary"] is not None and os.path.exists(os.path.join(d, "run.h5")) and \
                dig(r["summary"], "swim.whole_cycles")
            self._analysed[d] = plot_swim.analyse(d) if ok else None
        return self._analysed[d]


def paired(a, b, f):
    """f(a[seed], b[seed]) over the seeds both have."""
    return [f(a[s], b[s]) for s in sorted(set(a) & set(b), key=lambda x: (x is None, x))]


# ------------------------------------------------------------------- the items

SWIMS = {
    "U22": dict(swimmer__body="uniform", swimmer__a_over_lambda=0.22, swimmer__incline_deg=0),
    "T22": dict(swimmer__body="tapered", swimmer__a_over_lambda=0.22, swimmer__incline_deg=0),
    "U05": dict(swimmer__body="uniform", swimmer__a_over_lambda=0.05, swimmer__incline_deg=0),
    "T16": dict(swimmer__body="tapered", swimmer__a_over_lambda=0.16, swimmer__incline_deg=22),
}
LABEL = {"U22": "uniform, A/λ = 0.22", "T22": "tapered, A/λ = 0.22",
         "U05": "uniform, A/λ = 0.05",
         "T16": "tapered, A/λ = 0.16, 22° entry (one cycle, the tail 1 cm deep)"}


class Report:
    def __init__(self, study, figures):
        self.S = study
        self.fig_dir = figures
        self.rows = []   # (item, id, quantity, paper, ours, verdict)
        self.figs = {}   # item -> [png]
        self.counts = {}  # item -> (finished, planned)
        self.numbers = {}  # id -> the row with its numbers (paper.json)

    def row(self, item, rid, quantity, paper, e, verdict, form="{:.3g}", scale=1.0, ours=None):
        self.rows.append((item, rid, quantity, paper,
                          ours if ours is not None else e.text(form, scale), verdict))
        num = lambda x: float(x) if x is not None and np.isfinite(x) else None  # noqa: E731
        self.numbers[rid] = {"item": item, "quantity": quantity, "paper": paper,
                             "verdict": verdict, "ours": self.rows[-1][4],
                             "mean": num(e.mean) if e else None,
                             "half_95": num(e.half) if e else None, "n": e.n if e else None}

    def count(self, item, runs):
        f, p = self.counts.get(item, (0, 0))
        self.counts[item] = (f + len(Study.done(runs)), p + len(runs))

    def swim(self, key, path, item=None):
        runs = self.S.select("swims", **SWIMS[key])
        if item:
            self.count(item, runs)
        return self.S.values(runs, path)

    def save(self, item, fig, name):
        os.makedirs(self.fig_dir, exist_ok=True)
        p = os.path.join(self.fig_dir, name + ".png")
        fig.tight_layout()  # every figure: no panel's axis label over its neighbour
        fig.savefig(p + ".partial.png", dpi=150, bbox_inches="tight")
        os.replace(p + ".partial.png", p)
        plt.close(fig)
        self.figs.setdefault(item, []).append(p)

    # -- Fig. 3: wave efficiency, DEM and RFT
    def fig3(self):
        it = "Fig. 3"
        eta, bars = {}, []
        for key in ("U22", "T22"):
            v = self.swim(key, "swim.wave_efficiency", it)
            eta[key] = Est(v.values())
            self.row(it, f"eta_{key}", f"η, DEM, {LABEL[key]}",
                     "≈ 0.5 (the animal; the simulation 'agreed well')", eta[key],
                     judge_range(eta[key], *about(0.5)))
            bars.append((f"DEM {key[0].lower()}", eta[key]))
        rft = self.S.select("rft", swimmer__a_over_lambda=0.22)
        self.count(it, rft)
        for r in Study.done(rft):
            body, model = r["parameters"]["swimmer.body"], r["parameters"]["rft.model"]
            k = "U22" if body == "uniform" else "T22"
            er = r["summary"]["rft"]["wave_efficiency"]
            bars.append((f"RFT {model} {body[0]}", Est.of(er, np.nan, 1)))
            e = eta[k]
            if e.n:
                # er / eta - 1 over our interval of eta: the interval maps monotonically.
                m = er / e.mean - 1
                if np.isfinite(e.half):
                    lo, hi = er / e.hi - 1, er / e.lo - 1
                    ours = f"{100 * m:+.0f} % ({100 * lo:+.0f} to {100 * hi:+.0f} %, n = {e.n})"
                    v = "within" if hi >= 0.20 * (1 - ABOUT) and lo <= 0.25 * (1 + ABOUT) \
                        else "outside"
                else:
                    ours, v = f"{100 * m:+.0f} % (n = 1)", "one bed"
            else:
                ours, v = "—", "not run"
            self.row(it, f"eta_rft_{model}_{k}", f"RFT ({model}) η above the DEM's, {body}",
                     "20–25 % above (text: 'about 20 %'; speeds 'about 25 %')", None, v,
                     ours=ours)
        if any(b[1].n for b in bars):
            fig, ax = plt.subplots(figsize=(5, 3.2))
            for i, (lab, e) in enumerate(bars):
                if e.n == 0:  # not run: an empty slot under its label
                    continue
                ax.bar(i, e.mean, yerr=e.half if np.isfinite(e.half) else 0, capsize=4,
                       color="0.6" if lab.startswith("RFT") else "C0", hatch=""
                       if lab.startswith("RFT") else "//")
            ax.axhline(0.5, ls="--", color="k", lw=0.8, label="animal ≈ 0.5")
            ax.set_xticks(range(len(bars)))
            ax.set_xticklabels([b[0] for b in bars], rotation=30, fontsize=7)
            ax.set_ylabel("wave efficiency η")
            ax.legend(fontsize=7)
            ax.set_title("Fig. 3B: η at A/λ = 0.22, f = 4 Hz (95 % interval over beds)",
                         fontsize=8)
            self.save(it, fig, "fig3_eta")

    # -- Fig. 4: body kinematics
    def fig4(self):
        it = "Fig. 4"
        p2p = {k: self.swim(k, "swim.speed_oscillation_p2p_over_mean", it) for k in ("U22", "T22")}
        for k in ("U22", "T22"):
            e = Est(p2p[k].values())
            self.row(it, f"p2p_{k}", f"forward-speed oscillation, peak-to-peak / mean, {LABEL[k]}",
                     "≈ 60 %", e, judge_range(e, *about(0.6)), "{:.0f} %", 100)
            fr = self.swim(k, "swim.speed_oscillation_dominant_frequency_over_f")
            n2 = sum(1 for x in fr.values() if x == 2)
            self.row(it, f"f2_{k}", f"its dominant frequency / f, {LABEL[k]}", "2", None,
                     "not run" if not fr else ("within" if n2 == len(fr) else "outside"),
                     ours=f"2 in {n2} of {len(fr)} beds" if fr else "—")
            yaw = Est(self.swim(k, "swim.max_yaw_deg").values())
            self.row(it, f"yaw_{k}", f"largest yaw excursion (deg), {LABEL[k]}", "≈ 9°", yaw,
                     judge_range(yaw, *about(9.0)), "{:.1f}")
        r = Est(paired(p2p["T22"], p2p["U22"], lambda t, u: t / u - 1))
        self.row(it, "p2p_taper", "tapered forward oscillation relative to uniform",
                 "slightly smaller (< 0)", r, judge_sign(r, positive=False), "{:+.0f} %", 100)
        lat, settle, traces = {}, {}, {}
        for k in ("U22", "T22"):
            lat[k], settle[k], traces[k] = {}, [], []
            for run in Study.done(self.S.select("swims", **SWIMS[k])):
                a = self.S.analysed(run)
                if a is None:
                    continue
                lat[k][run.get("seed")] = float(np.sqrt(np.mean((a["vy"] - a["vy"].mean()) ** 2)))
                traces[k].append(a)
                d = first_cycle_deviation(a)
                if d is not None:
                    settle[k].append(d)
        r = Est(paired(lat["T22"], lat["U22"], lambda t, u: t / u - 1))
        self.row(it, "lat_taper", "tapered lateral-speed oscillation (RMS) relative to uniform",
                 "larger (> 0)", r, judge_sign(r), "{:+.0f} %", 100)
        for k in ("U22", "T22"):
            e = Est(settle[k])
            self.row(it, f"settle_{k}",
                     f"first cycle after 1/4 cycle against the later cycles' pattern, {LABEL[k]}: "
                     "RMS difference of the forward speed / the later cycles' own",
                     "steady within 1/4 cycle (not above 1)", e, judge_at_most(e, 1.0), "{:.2f}")
        # The cause test: the uniform swim in the denser beds, bed by bed.
        dense = self.S.select("swims_dense")
        self.count(it, dense)
        for key, name in (("speed_oscillation_p2p_over_mean", "forward-speed oscillation"),
                          ("mean_forward_speed_m_s", "mean forward speed"),
                          ("mean_head_drag_n", "mean head drag")):
            d = self.S.values(dense, "swim." + key)
            n = self.swim("U22", "swim." + key)
            r = Est(paired(d, n, lambda a, b: a / b - 1))
            self.row(it, f"dense_{key.split('_')[0]}_{key.split('_')[1]}",
                     f"cause test: {name} in the denser beds (interior 0.636) relative to the "
                     "natural (0.628), uniform 0.22", "— (not in the paper)", r,
                     judge_denser(r), "{:+.0f} %", 100)
        if traces["U22"] or traces["T22"]:
            fig, ax = plt.subplots(1, 3, figsize=(11, 3))
            for k, c in (("U22", "C0"), ("T22", "C3")):
                for j, (name, scale, unit) in enumerate((("vx", 100, "cm/s"), ("vy", 100, "cm/s"),
                                                         ("yaw", 180 / np.pi, "deg"))):
                    curves = [phase_average(a, a[name]) for a in traces[k]]
                    if not curves:
                        continue
                    draw_band(ax[j], curves, c, f"{LABEL[k]} (n = {len(curves)})", scale)
                    ax[j].set_ylabel(f"{name} ({unit})")
                    ax[j].set_xlabel("phase of the cycle")
            ax[0].legend(fontsize=7)
            fig.suptitle("Fig. 4: forward and lateral CoM speed and yaw over a cycle "
                         "(cycle average per bed; band: 95 % over beds)", fontsize=9)
            self.save(it, fig, "fig4_kinematics")

    # -- Fig. 5: y_RMS along the body and its correlations
    def fig5(self):
        it = "Fig. 5"
        prof = {}
        for k in ("U22", "T22", "T16"):
            runs = self.S.select("swims", **SWIMS[k])
            self.count(it, runs)
            prof[k] = [a for a in (self.S.analysed(r) for r in Study.done(runs)) if a]
        # The paper's minima near 0.2 and 0.8 are of the two bodies it shows: the uniform
        # at 0.22 (Fig. 5D) and the tapered at 0.16 entering at 22 degrees (Fig. 5C). The
        # tapered body at 0.22 in the horizontal plane is not in Fig. 5: shown, not judged.
        for k in ("U22", "T16", "T22"):
            shown = k != "T22"
            mins = [local_minima(a["prof"]["s_segment"], a["prof"]["y_rms_m"]) for a in prof[k]]
            for j, target in enumerate((0.2, 0.8)):
                e = Est([m[j] for m in mins])
                self.row(it, f"ymin{j}_{k}", f"y_RMS minimum in the {'tail' if j == 0 else 'head'}"
                         f" half (s/L from the tail), {LABEL[k]}",
                         f"near {target}" if shown else "— (not in Fig. 5)", e,
                         judge_range(e, *about(target)) if shown
                         else "no paper number" if e.n else "not run", "{:.2f}")
        com = Est([np.interp(0.5, a["prof"]["s_segment"], a["prof"]["corr_y_com"])
                   for a in prof["U22"]])
        self.row(it, "corr_com_mid", "⟨y y_CoM⟩ / y_RMS² at mid-body, uniform 0.22",
                 "> 0 (the CoM enhances the central segments)", com, judge_sign(com), "{:.2f}")
        yaw = Est([np.mean([np.interp(s, a["prof"]["s_segment"], a["prof"]["corr_y_yaw"])
                            for s in local_minima(a["prof"]["s_segment"], a["prof"]["y_rms_m"])])
                   for a in prof["U22"]])
        self.row(it, "corr_yaw_min", "⟨y y_yaw⟩ / y_RMS² at the two minima, uniform 0.22",
                 "< 0 (the yaw makes the minima)", yaw, judge_sign(yaw, positive=False), "{:.2f}")
        slope = Est([y_rms_slope(a) for a in prof["T16"]])
        self.row(it, "trend_T16", "d y_RMS / d(s/L) (s from the tail), tapered 0.16 at 22°",
                 "< 0 (increasing from head to tail)", slope, judge_sign(slope, positive=False),
                 "{:.2g} mm", 1e3)
        # The paper (Fig. 5 text): the amplitude's increase towards the tail "only appears in
        # the simulations with entry angles of 22°": level swims have no such trend.
        for k in ("U22", "T22"):
            e = Est([y_rms_slope(a) for a in prof[k]])
            self.row(it, f"trend_{k}", f"d y_RMS / d(s/L) (s from the tail), {LABEL[k]}, level",
                     "not < 0 (the increase towards the tail only at a 22° entry)", e,
                     judge_at_least(e, 0.0), "{:.2g} mm", 1e3)
        # Cause tests of ymin0_T16 (no paper number): the inclined swim is measured over
        # one cycle, so each level body's minimum measured over one cycle at a time (per
        # bed the mean over its cycles); and the tapered body at 0.16 swimming one cycle
        # level at the paper depth (stage swims_level, one bed), between the tapered body
        # at 0.22 level and at 0.16 entering at 22 degrees.
        for k in ("U22", "T22"):
            single = []
            for a in prof[k]:
                m = []
                for c in range(int(a["cycles"])):
                    p = plot_swim.analyse(a["prof"]["run"], (c, c + 1), temperature=False)["prof"]
                    m.append(local_minima(p["s_segment"], p["y_rms_m"])[0])
                single.append(np.mean(m))
            e = Est(single)
            self.row(it, f"ymin0_{k}_one_cycle", "cause test: the tail-half minimum, "
                     f"{LABEL[k]}, measured over one cycle at a time (per bed the mean over "
                     "its cycles)", "— (not in the paper)", e,
                     "no paper number" if e.n else "not run", "{:.2f}")
        runs = self.S.select("swims_level")
        self.count(it, runs)
        level = [a for a in (self.S.analysed(r) for r in Study.done(runs)) if a]
        e = Est([local_minima(a["prof"]["s_segment"], a["prof"]["y_rms_m"])[0] for a in level])
        self.row(it, "ymin0_T16_level", "cause test: the same minimum, tapered 0.16 swimming "
                 "one cycle level at the paper depth", "— (not in the paper)", e,
                 "no paper number" if e.n else "not run", "{:.2f}")
        e = Est([y_rms_slope(a) for a in level])
        self.row(it, "trend_T16_level", "d y_RMS / d(s/L), tapered 0.16 swimming one cycle "
                 "level at the paper depth", "not < 0 (the increase towards the tail only at "
                 "a 22° entry)", e, judge_at_least(e, 0.0), "{:.2g} mm", 1e3)
        r = Est(paired({a["summary"]["scene"]["seed"]: np.mean(a["prof"]["y_rms_m"])
                        for a in prof["T16"]},
                       {a["summary"]["scene"]["seed"]: np.mean(a["prof"]["y_rms_m"])
                        for a in prof["U22"]}, lambda t, u: t / u - 1))
        self.row(it, "mag_T16", "mean y_RMS of tapered 0.16 at 22° relative to uniform 0.22",
                 "smaller (< 0)", r, judge_sign(r, positive=False), "{:+.0f} %", 100)
        if any(prof.values()):
            fig, ax = plt.subplots(1, 2, figsize=(10, 3.2))
            for k, c in (("U22", "C0"), ("T22", "C3"), ("T16", "C2")):
                if not prof[k]:
                    continue
                s = np.array(prof[k][0]["prof"]["s_segment"])
                draw_band(ax[0], [(s, np.array(a["prof"]["y_rms_m"])) for a in prof[k]], c,
                          f"{LABEL[k]} (n = {len(prof[k])})", 100)
            if level:
                draw_band(ax[0], [(np.array(a["prof"]["s_segment"]), np.array(a["prof"]["y_rms_m"]))
                                  for a in level], "C1",
                          f"tapered, A/λ = 0.16, level, one cycle (cause test, n = {len(level)})",
                          100)
            for x in (0.2, 0.8):
                ax[0].axvline(x, ls=":", color="k", lw=0.8)
            ax[0].set_xlabel("s / L (0 tail, 1 snout)")
            ax[0].set_ylabel("y_RMS (cm)")
            ax[0].legend(fontsize=7)
            for name, c in (("corr_y_com", "C0"), ("corr_y_yaw", "C3")):
                if prof["U22"]:
                    s = np.array(prof["U22"][0]["prof"]["s_segment"])
                    draw_band(ax[1], [(s, np.array(a["prof"][name])) for a in prof["U22"]], c,
                              name.replace("corr_", "⟨y ") + "⟩ / y_RMS²")
            ax[1].axhline(0, color="k", lw=0.5)
            ax[1].set_xlabel("s / L")
            ax[1].legend(fontsize=7)
            fig.suptitle("Fig. 5D/E: y_RMS along the body and its CoM and yaw parts "
                         "(uniform 0.22); band: 95 % over beds", fontsize=9)
            self.save(it, fig, "fig5_y_rms")

    # -- Figs. 6 and 7: forces at A/lambda 0.05 and 0.22, DEM and the empirical relations
    def fig7(self):
        it = "Figs. 6–7"
        d22 = self.swim("U22", "swim.mean_head_drag_n", it)
        d05 = self.swim("U05", "swim.mean_head_drag_n", it)
        r = Est(paired(d05, d22, lambda a, b: a / b - 1))
        self.row(it, "drag_05", "head drag at A/λ = 0.05 relative to 0.22 (uniform)",
                 "≈ 50 % smaller", r, judge_range(r, *about(-0.5)), "{:+.0f} %", 100)
        along = {}
        for k in ("U22", "U05"):
            runs = self.S.select("rft_along", **SWIMS[k])
            self.count(it, runs)
            along[k] = {r.get("seed"): r["summary"]["rft_along"] for r in Study.done(runs)}
        th = {k: {s: v["mean_body_thrust_n"]["dem"] for s, v in along[k].items()} for k in along}
        r = Est(paired(th["U05"], th["U22"], lambda a, b: a / b - 1))
        self.row(it, "thrust_05", "DEM body thrust at A/λ = 0.05 relative to 0.22 (uniform)",
                 "≈ 50 % smaller", r, judge_range(r, *about(-0.5)), "{:+.0f} %", 100)
        for k in ("U22", "U05"):
            net = Est([v["mean_body_thrust_n"]["rft"] - v["mean_head_drag_n"]["rft"]
                       for v in along[k].values()])
            self.row(it, f"rft_net_{k}", f"net forward force of the empirical relations along "
                     f"the DEM's kinematics (N), {LABEL[k]}", "> 0 (they overestimate thrust)",
                     net, judge_sign(net), "{:.3g}")
            hd = Est([v["mean_head_drag_n"]["rft"] / v["mean_head_drag_n"]["dem"] - 1
                      for v in along[k].values()])
            self.row(it, f"rft_head_{k}", f"head drag, empirical relations relative to the DEM, "
                     f"{LABEL[k]}", "'quantitatively agreed' (read as 0 ± 10 %)", hd,
                     judge_range(hd, -ABOUT, ABOUT), "{:+.0f} %", 100)
        curves, emp = {}, {}
        for k in ("U22", "U05"):
            curves[k] = [a for a in (self.S.analysed(r) for r in
                                     Study.done(self.S.select("swims", **SWIMS[k]))) if a]
            emp[k] = [e for e in (along_series(r) for r in
                                  Study.done(self.S.select("rft_along", **SWIMS[k]))) if e]
        if any(curves.values()):
            fig, ax = plt.subplots(1, 2, figsize=(10, 3.2))
            for k, c, ce in (("U22", "k", "C2"), ("U05", "C0", "C9")):
                for j, name in enumerate(("drag", "netx")):
                    cs = [phase_average(a, a[name]) for a in curves[k]]
                    if cs:
                        draw_band(ax[j], cs, c, f"DEM {LABEL[k]} (n = {len(cs)})")
                    es = [phase_average(e, e[name]) for e in emp[k]]
                    if es:
                        draw_band(ax[j], es, ce, f"empirical relations, {LABEL[k]} (n = "
                                  f"{len(es)})", ls="--")
            ax[0].set_ylabel("head drag (N)")
            ax[1].set_ylabel("net forward force (N)")
            for a_ in ax:
                a_.set_xlabel("phase of the cycle")
                a_.legend(fontsize=6)
            fig.suptitle("Fig. 7: head drag and net forward force over a cycle, the DEM and the "
                         "empirical relations along its kinematics; band: 95 % over beds",
                         fontsize=9)
            self.save(it, fig, "fig7_forces")
        # Fig. 6: segment forces at four instants of the last cycle, one bed.
        shown = [(k, e) for k in ("U05", "U22") for e in emp[k][:1]]
        if shown:
            fig, ax = plt.subplots(len(shown), 4, figsize=(12, 2.4 * len(shown)), squeeze=False)
            for row, (k, e) in enumerate(shown):
                # 1.5 cm for the 95th percentile of the forces of either kind.
                ref = max(np.percentile(np.linalg.norm(e["dem"], axis=2), 95),
                          np.percentile(np.linalg.norm(e["rft"][:, :60], axis=2), 95))
                last = max(0.0, np.floor((e["t"] * e["freq"]).max() + 1e-6) - 1)
                for col in range(4):
                    x = ax[row, col]
                    q = int(np.argmin(np.abs(e["t"] * e["freq"] - (last + col / 4))))
                    P = e["links"][q][:, :2] * 100
                    x.plot(P[:, 0], P[:, 1], "-", color="0.6", lw=4, solid_capstyle="round")
                    sc = 1.5 / max(ref, 1e-12)  # cm per N
                    for F, c, lab in ((e["dem"][q], "k", "DEM"), (e["rft"][q][:60], "C3",
                                                                   "empirical")):
                        x.quiver(P[::3, 0], P[::3, 1], F[::3, 0] * sc, F[::3, 1] * sc,
                                 angles="xy", scale_units="xy", scale=1, color=c, width=0.004,
                                 label=lab)
                    # Room for the arrows (at most about 1.5 cm) around the body, which
                    # at a small amplitude is nearly straight.
                    x.set_xlim(P[:, 0].min() - 1.8, P[:, 0].max() + 1.8)
                    x.set_ylim(P[:, 1].min() - 1.8, P[:, 1].max() + 1.8)
                    x.set_aspect("equal")
                    x.set_title(f"{LABEL[k]}, phase {col / 4:.2f}", fontsize=7)
                    x.tick_params(labelsize=6)
                ax[row, 0].legend(fontsize=6, loc="lower left")
            fig.suptitle("Fig. 6: force on every third segment (arrows: 1.5 cm = the 95th "
                         "percentile of the forces), the DEM and the empirical relations, one "
                         "bed; x, y in cm",
                         fontsize=9)
            fig.tight_layout()
            self.save(it, fig, "fig6_segment_forces")

    # -- Fig. 8: the oscillating rod
    def fig8(self):
        it = "Fig. 8"
        runs = self.S.select("oscillate")
        self.count(it, runs)

        def case(f, A):
            rs = Study.done(self.S.select("oscillate", drag__frequency=f, drag__amplitude=A))
            return [x for r in rs for x in r["summary"]["drag"]["rise_fraction_of_half_cycle"]], rs
        a4, r4 = case(4, 0.0159)
        a1, r1 = case(1, 0.0159)
        small, rs = case(4, 0.002)
        e = Est(a4)
        self.row(it, "rise_4hz", "fraction of a half-cycle to reach 90 % of the steady force, "
                 "4 Hz, A of A/λ = 0.22 (over half-cycles, one bed)", "≈ 1/5", e,
                 judge_range(e, *about(0.2)), "{:.2f}")
        d = welch(a1, a4)
        self.row(it, "rise_freq", "the same at 1 Hz minus at 4 Hz", "no significant change", d,
                 judge_zero(d), "{:+.2f}")
        d = welch(small, a4)
        self.row(it, "rise_amp", "the same at A = 2 mm minus at A = 15.9 mm (4 Hz)",
                 "larger (> 0)", d, judge_sign(d), "{:+.2f}")
        done = [(f"f = {f} Hz, A = {1e3 * A:g} mm", r) for (f, A), rr in
                (((4, 0.0159), r4), ((1, 0.0159), r1), ((4, 0.002), rs)) for r in rr
                if os.path.exists(os.path.join(r["dir"], "run.h5"))]
        if done:
            fig, ax = plt.subplots(len(done), 1, figsize=(7, 2.2 * len(done)), squeeze=False)
            for x, (lab, r) in zip(ax[:, 0], done):
                with h5py.File(os.path.join(r["dir"], "run.h5"), "r") as h:
                    t = h["observables/rod/lateral_force/time"][:]
                    F = h["observables/rod/lateral_force/value"][:]
                freq = float(r["parameters"]["drag.frequency"])
                x.plot(t * freq, F, lw=0.8)
                x.set_title(lab, fontsize=8)
                x.set_ylabel("lateral force (N)")
            ax[-1, 0].set_xlabel("time × f (cycles)")
            fig.suptitle("Fig. 8: lateral force on the oscillating rod", fontsize=9)
            fig.tight_layout()
            self.save(it, fig, "fig8_oscillate")

    # -- Fig. 9: the tapered head
    def fig9(self):
        it = "Fig. 9"
        du, dt = (self.swim(k, "swim.mean_head_drag_n", it) for k in ("U22", "T22"))
        r = Est(paired(dt, du, lambda t, u: t / u - 1))
        self.row(it, "head_taper", "tapered head drag relative to the blunt head",
                 "18 % smaller", r, judge_range(r, *about(-0.18)), "{:+.0f} %", 100)
        vu, vt = (self.swim(k, "swim.mean_forward_speed_m_s") for k in ("U22", "T22"))
        r = Est(paired(vt, vu, lambda t, u: t / u - 1))
        self.row(it, "speed_taper", "tapered speed relative to uniform", "20 % higher", r,
                 judge_range(r, *about(0.20)), "{:+.0f} %", 100)
        if du or dt:
            fig, ax = plt.subplots(1, 2, figsize=(7, 3))
            for j, vals in enumerate(((du, dt), (vu, vt))):
                for i, (v, c) in enumerate(zip(vals, ("C0", "C3"))):
                    e = Est(v.values())
                    ax[j].bar(i, e.mean, yerr=e.half if np.isfinite(e.half) else 0, capsize=4,
                              color=c)
                ax[j].set_xticks([0, 1])
                ax[j].set_xticklabels(["uniform", "tapered"])
            ax[0].set_ylabel("mean head drag (N)")
            ax[1].set_ylabel("mean forward speed (m/s)")
            fig.suptitle("Fig. 9: tapered against uniform, A/λ = 0.22 (95 % over beds)",
                         fontsize=9)
            fig.tight_layout()
            self.save(it, fig, "fig9_taper")

    # -- Figs. 10 and 11: torque, power, granular temperature
    def fig10(self):
        it = "Figs. 10–11"
        prof = {}
        for k in ("U22", "T22"):
            runs = self.S.select("swims", **SWIMS[k])
            self.count(it, runs)
            prof[k] = [a for a in (self.S.analysed(r) for r in Study.done(runs)) if a]
            e = Est([a["prof"]["s_joint"][int(np.argmax(a["prof"]["tau_rms_n_m"]))]
                     for a in prof[k]])
            self.row(it, f"tau_max_{k}", f"position of the largest τ_RMS (s/L), {LABEL[k]}",
                     "near the centre (0.5)", e, judge_range(e, *about(0.5)), "{:.2f}")
            e = Est([max(abs(a["prof"]["joint_power_mean_w"][0]),
                         abs(a["prof"]["joint_power_mean_w"][-1]))
                     / max(a["prof"]["joint_power_mean_w"]) for a in prof[k]])
            self.row(it, f"end_power_{k}", f"end actuators' |mean power| / the largest, {LABEL[k]}",
                     "nearly zero (read as < 10 %)", e, judge_range(e, -1, ABOUT), "{:.0f} %", 100)
            e = Est(self.swim(k, "swim.head_power_share").values())
            self.row(it, f"head_share_{k}", f"head's share of the power to the medium, {LABEL[k]}",
                     "≈ 30 %", e, judge_range(e, *about(0.3)), "{:.0f} %", 100)
            e = Est([max(a["prof"]["granular_temperature_max_m2_s2"]) for a in prof[k]
                     if a["prof"].get("granular_temperature_max_m2_s2")])
            self.row(it, f"temp_{k}", f"largest granular temperature at the body's depth "
                     f"(m² s⁻²), {LABEL[k]}", "no number (Fig. 11C: near the body only)", e,
                     "no paper number" if e.n else "not run", "{:.2g}")
        pu, pt = (self.swim(k, "swim.mean_actuator_power_w") for k in ("U22", "T22"))
        r = Est(paired(pt, pu, lambda t, u: t / u - 1))
        self.row(it, "power_taper", "tapered actuator power relative to uniform",
                 "≈ 20 % smaller", r, judge_range(r, *about(-0.2)), "{:+.0f} %", 100)
        if any(prof.values()):
            fig, ax = plt.subplots(1, 3, figsize=(12, 3.2))
            for k, c in (("U22", "k"), ("T22", "C0")):
                if not prof[k]:
                    continue
                for j, (name, sk, scale, unit) in enumerate(
                        (("tau_rms_n_m", "s_joint", 1e3, "τ_RMS (mN m)"),
                         ("joint_power_mean_w", "s_joint", 1e3, "actuator power (mW)"),
                         ("segment_power_mean_w", "s_segment", 1e3, "power to the medium (mW)"))):
                    s = np.array(prof[k][0]["prof"][sk])
                    draw_band(ax[j], [(s, np.array(a["prof"][name])) for a in prof[k]], c,
                              f"{LABEL[k]} (n = {len(prof[k])})", scale)
                    ax[j].set_ylabel(unit)
                    ax[j].set_xlabel("s / L (0 tail, 1 snout)")
            ax[0].legend(fontsize=7)
            fig.suptitle("Figs. 10B and 11A/B along the body; band: 95 % over beds", fontsize=9)
            fig.tight_layout()
            self.save(it, fig, "fig10_11_profiles")

    # -- Fig. 12 and Table 3: power against frequency
    def fig12(self):
        it = "Fig. 12 / Table 3"
        pts = {}
        for body, key, slope in (("uniform", "U22", 0.39), ("tapered", "T22", 0.32)):
            runs = self.S.select("frequency", swimmer__body=body) + \
                [r for r in self.S.select("swims", **SWIMS[key]) if r.get("seed") == 1]
            self.count(it, runs)
            pts[body] = []
            for r in Study.done(runs):
                s = r["summary"]
                f = float(s["scene"]["swimmer"]["frequency"])
                pts[body].append((f, s["swim"]["mean_actuator_power_w"], power_sd(r),
                                  s["swim"]["cost_of_transport_j_per_kg_m"],
                                  s["swim"]["mean_forward_speed_m_s"]))
            P = np.array(sorted(pts[body])) if pts[body] else np.zeros((0, 5))
            k = origin_fit(P[:, 0], P[:, 1]) if len(P) else Est([])
            self.row(it, f"slope_{body}", f"actuator power / f through the origin (J), {body} "
                     f"({len(P)} frequenc{'y' if len(P) == 1 else 'ies'}, one bed; interval from "
                     "the fit)", f"{slope} J",
                     k, judge_range(k, *about(slope)) if len(P) >= 2 else
                     ("one bed" if len(P) else "not run"), "{:.3f}")
            c = line_fit(P[:, 0], P[:, 3] / P[:, 3].mean()) if len(P) else Est([])
            self.row(it, f"cot_f_{body}", f"d CoT / d f relative to the mean CoT (1/Hz), {body}",
                     "0 (CoT independent of f)", c, judge_zero(c) if len(P) >= 3 else
                     ("one bed" if len(P) else "not run"), "{:+.3f}")
        e = Est(self.swim("T22", "swim.cost_of_transport_dimensionless").values())
        self.row(it, "cot_T22", "dimensionless CoT P / (m g v), tapered 0.22, 4 Hz", "≈ 40", e,
                 judge_range(e, *about(40)), "{:.0f}")
        if any(pts.values()):
            fig, ax = plt.subplots(figsize=(5, 3.4))
            for (body, slope), c in zip((("uniform", 0.39), ("tapered", 0.32)), ("k", "C0")):
                P = np.array(sorted(pts[body])) if pts[body] else None
                if P is None:
                    continue
                ax.errorbar(P[:, 0], P[:, 1], yerr=P[:, 2], fmt="o", color=c, capsize=3,
                            label=f"{body} (bars: SD of the fluctuations)")
                k = origin_fit(P[:, 0], P[:, 1])
                x = np.linspace(0, P[:, 0].max(), 10)
                ax.plot(x, k.mean * x, "--", color=c, lw=0.8, label=f"fit {k.mean:.3f} J")
                ax.plot(x, slope * x, ":", color=c, lw=0.8, label=f"paper {slope} J")
            ax.set_xlabel("f (Hz)")
            ax.set_ylabel("actuator power (W)")
            ax.legend(fontsize=6)
            ax.set_title("Fig. 12: power against frequency (one bed)", fontsize=9)
            self.save(it, fig, "fig12_power")

    # -- Table 2 and Fig. 2: the rod-drag laws per bed
    def table2(self):
        it = "Table 2 / Fig. 2"
        runs = self.S.select("rods")
        self.count(it, runs)
        by_seed = {}
        for r in Study.done(runs):
            d = r["summary"]["drag"]
            by_seed.setdefault(r.get("seed"), []).append(
                (float(r["parameters"]["drag.angle_deg"]), d["long_faces"]["F_perp_n"],
                 d["long_faces"]["F_par_n"], d["end_caps"]["F_perp_n"], d["end_caps"]["F_par_n"]))
        fits = {"body": [], "head": []}
        full = {s: np.array(sorted(v)) for s, v in by_seed.items() if len(v) >= 5}
        for s, R in full.items():
            fits["body"].append(drag.fit(np.radians(R[:, 0]), R[:, 1], R[:, 2]))
            fits["head"].append(drag.fit(np.pi / 2 - np.radians(R[:, 0]), R[:, 4], R[:, 3]))
        def bend(g):
            """How far C_S sin(atan(g sin psi)) falls below its linear part at psi = 90 deg."""
            return 1 - np.sin(np.arctan(g)) / g if g > 0 else 0.0

        for law in ("body", "head"):
            F = np.array(fits[law]) if fits[law] else np.zeros((0, 4))
            # Where the fit finds the law straight (its gamma so small that the law
            # departs from C_S gamma sin psi by under 0.1 % at any angle), the data
            # fix only the product C_S gamma: C_S and gamma alone are not judged
            # (docs/paper-causes.yaml, head_0).
            flat = len(F) > 0 and bend(float(np.mean(F[:, 3]))) < 0.001
            for j, name in enumerate(("C_S (N)", "C_F (N)", "C_L (N)", "γ")):
                e = Est(F[:, j])
                p = drag.TABLE2[law][j]
                v = judge_range(e, p - 0.005, p + 0.005)
                if flat and j in (0, 3) and v in ("within", "outside"):
                    v = "not identified"
                self.row(it, f"{law}_{j}", f"{law} law {name} ({len(F)} beds with ≥ 5 angles)",
                         f"{p}", e, v, "{:.3g}")
            e = Est(F[:, 0] * F[:, 3])
            p = drag.TABLE2[law][0] * drag.TABLE2[law][3]
            self.row(it, f"{law}_CSg", f"{law} law C_S γ (N), the slope at small angles",
                     f"{p:.3g}", e, judge_range(e, p * (1 - 0.005 / drag.TABLE2[law][3]) - 0.005,
                                                p * (1 + 0.005 / drag.TABLE2[law][3]) + 0.005),
                     "{:.3g}")
        if full:
            fig, ax = plt.subplots(1, 2, figsize=(10, 3.6))
            x = np.linspace(0, np.pi / 2, 100)
            for s, R in full.items():
                ax[0].plot(R[:, 0], R[:, 1], "o", ms=3, color="C0")
                ax[0].plot(R[:, 0], R[:, 2], "s", ms=3, color="C1")
                ax[1].plot(90 - R[:, 0], R[:, 4], "o", ms=3, color="C0")
                ax[1].plot(90 - R[:, 0], R[:, 3], "s", ms=3, color="C1")
            for j, law in enumerate(("body", "head")):
                c = np.mean(fits[law], axis=0)
                P = drag.TABLE2[law]
                ax[j].plot(np.degrees(x), drag.f_perp(x, c[0], c[3]), "C0-", label="F_⊥ fit (mean)")
                ax[j].plot(np.degrees(x), drag.f_par(x, c[1], c[2]), "C1-", label="F_∥ fit (mean)")
                ax[j].plot(np.degrees(x), drag.f_perp(x, P[0], P[3]), "k:", label="F_⊥ Table 2")
                ax[j].plot(np.degrees(x), drag.f_par(x, P[1], P[2]), "k-.", label="F_∥ Table 2")
                ax[j].set_xlabel("ψ (deg)" if law == "body" else "90° − ψ (deg)")
                ax[j].set_ylabel("force (N)")
                ax[j].set_title(f"{law} law: points, one colour per component, all beds",
                                fontsize=8)
                ax[j].legend(fontsize=6)
            fig.tight_layout()
            self.save(it, fig, "fig2_rod_laws")

    # -- The rod at both packings (scenes/studies/paper_beds.yaml)
    def table2_phi(self, beds):
        it = "Table 2 / Fig. 2"
        B, H = drag.TABLE2["body"], drag.TABLE2["head"]

        def law_range(f, *cs):
            """eq. 3 over Table 2's constants +/- 0.005 (their last digit)."""
            import itertools
            vals = [f(*[c + d for c, d in zip(cs, ds)])
                    for ds in itertools.product((-0.005, 0.005), repeat=len(cs))]
            return min(vals), max(vals)
        cases = [("broadside", 90, "long_faces.F_perp_n", "long faces F⊥ at ψ = 90°",
                  law_range(lambda C, g: drag.f_perp(np.pi / 2, C, g), B[0], B[3])),
                 ("axial_caps", 0, "end_caps.F_par_n", "end caps at ψ = 0° (the head law)",
                  law_range(lambda C, g: drag.f_perp(np.pi / 2, C, g), H[0], H[3])),
                 ("axial_faces", 0, "long_faces.F_par_n", "long faces F∥ at ψ = 0°",
                  law_range(lambda F, L: drag.f_par(0.0, F, L), B[1], B[2]))]
        got = {}
        for name, psi, key, what, (lo, hi) in cases:
            for pack, label in (("natural", "natural pour (interior 0.628, container 0.60)"),
                                ("dense", "annealed to interior 0.636")):
                runs = beds.select(f"drags_{pack}", drag__angle_deg=psi) if beds else []
                v = beds.values(runs, "drag." + key) if beds else {}
                got[(name, pack)] = v
                e = Est(v.values())
                self.row(it, f"rod_{name}_{pack}", f"square rod, 7.6 cm, {what} (N), {label}; "
                         "scenes/studies/paper_beds.yaml", f"{0.5 * (lo + hi):.3g} (eq. 3, "
                         "Table 2)", e, judge_range(e, lo, hi), "{:.3g}")
            r = Est(paired(got[(name, "dense")], got[(name, "natural")], lambda a, b: a / b - 1))
            self.row(it, f"rod_{name}_phi", "the same, dense relative to natural", "—", r,
                     judge_denser(r), "{:+.1f} %", 100)

    # -- Speed against A/lambda, DEM and RFT
    def amplitude(self):
        it = "Speed vs A/λ"
        runs = self.S.select("amplitude") + \
            [r for a in (0.05, 0.22) for r in self.S.select("swims", swimmer__body="uniform",
                                                            swimmer__a_over_lambda=a,
                                                            swimmer__incline_deg=0)
             if r.get("seed") == 1]
        self.count(it, runs)
        dem = sorted((float(r["summary"]["scene"]["swimmer"]["a_over_lambda"]),
                      r["summary"]["swim"]["mean_forward_speed_m_s"]) for r in Study.done(runs))
        if len(dem) >= 3:
            x = vertex(*zip(*dem))
            v = "within" if about(0.2)[0] <= x <= about(0.2)[1] else "outside"
            self.row(it, "opt_dem", f"A/λ of the fastest DEM swim, uniform ({len(dem)} amplitudes, "
                     "one bed; parabola through the top three)", "≈ 0.2", None,
                     v + " (one bed, no interval)", ours=f"{x:.3f}")
        else:
            self.row(it, "opt_dem", "A/λ of the fastest DEM swim, uniform", "≈ 0.2", None,
                     "not run", ours=f"{len(dem)} of ≥ 3 amplitudes")
        rft = {}
        rr = self.S.select("rft", swimmer__body="uniform")
        self.count(it, rr)
        for r in Study.done(rr):
            rft.setdefault(r["parameters"]["rft.model"], []).append(
                (r["summary"]["rft"]["a_over_lambda"], r["summary"]["rft"]["speed_m_s"]))
        for model, pts in sorted(rft.items()):
            x = vertex(*zip(*pts)) if len(pts) >= 3 else float("nan")
            self.row(it, f"opt_rft_{model}", f"A/λ of the fastest RFT ({model}) swim, uniform",
                     "≈ 0.2", None, ("within" if about(0.2)[0] <= x <= about(0.2)[1] else
                                     "outside") + " (deterministic)", ours=f"{x:.3f}")
            d = dict(pts)
            both = [(a, d[a] / v - 1) for a, v in dem if a in d]
            if both:
                m = np.mean([b for _, b in both])
                self.row(it, f"rft_over_dem_{model}", f"RFT ({model}) speed above the DEM's, mean "
                         f"over {len(both)} amplitude{'' if len(both) == 1 else 's'} (one bed)",
                         "≈ 25 %", None,
                         ("within" if about(0.25)[0] <= m <= about(0.25)[1] else "outside")
                         + " (one bed)", ours=f"{100 * m:+.0f} %")
        if dem or rft:
            fig, ax = plt.subplots(figsize=(5, 3.4))
            if dem:
                ax.plot(*zip(*dem), "ko-", label="DEM, uniform (one bed)")
            for model, pts in sorted(rft.items()):
                ax.plot(*zip(*sorted(pts)), "--", label=f"RFT {model}, uniform")
            ax.axvline(0.2, ls=":", color="0.5")
            ax.set_xlabel("A/λ")
            ax.set_ylabel("mean forward speed (m/s)")
            ax.legend(fontsize=7)
            ax.set_title("speed against A/λ, f = 4 Hz", fontsize=9)
            self.save(it, fig, "speed_vs_amplitude")


def phase_average(a, y, bins=20):
    """Cycle average of y over the run's whole cycles, at bin centres of the phase."""
    ph = (a["t"] * a["freq"]) % 1.0
    b = np.minimum((ph * bins).astype(int), bins - 1)
    return (np.arange(bins) + 0.5) / bins, np.array([y[b == k].mean() if (b == k).any() else
                                                     np.nan for k in range(bins)])


def band(curves):
    """x, mean, 95 % low, high over curves [(x, y)] on one x."""
    m, _, lo, hi = plot_study.interval([c[1] for c in curves])
    return curves[0][0], m, lo, hi


def draw_band(ax, curves, color, label, scale=1.0, ls="-"):
    """The mean of curves [(x, y)] on one x, with its 95 % band over them."""
    x, m, lo, hi = band(curves)
    ax.plot(x, scale * m, color=color, ls=ls, label=label)
    ax.fill_between(x, scale * lo, scale * hi, color=color, alpha=0.2, lw=0)


def first_cycle_deviation(a, bins=20):
    """The first cycle's forward speed after its first quarter against the
    mean of the later cycles, RMS over phase, over the same RMS of each later
    cycle against the mean of the others (1: as steady as the later cycles)."""
    n = int(a["cycles"])
    if n < 3:
        return None
    c = np.floor(a["t"] * a["freq"]).astype(int)
    ph = (a["t"] * a["freq"]) % 1.0
    b = np.minimum((ph * bins).astype(int), bins - 1)
    prof = np.full((n, bins), np.nan)
    for k in range(n):
        for j in range(bins):
            m = (c == k) & (b == j)
            if m.any():
                prof[k, j] = a["vx"][m].mean()
    late = slice(bins // 4, bins)

    def dev(k):
        others = np.nanmean(np.delete(prof, k, axis=0)[1:] if k == 0 else
                            np.delete(prof, [0, k], axis=0), axis=0)
        return np.sqrt(np.nanmean((prof[k, late] - others[late]) ** 2))
    ref = np.mean([dev(k) for k in range(1, n)]) if n >= 3 else np.nan
    return float(dev(0) / ref) if ref > 0 else None


def along_series(r):
    """The empirical relations' head drag and net forward force along a swim's
    kinematics (an rft_along run's run.h5), with the swim's segment positions
    and the DEM's segment forces at the same samples; None without run.h5."""
    p = os.path.join(r["dir"], "run.h5")
    if r["summary"] is None or not os.path.exists(p):
        return None
    kin = r["summary"]["rft_along"]["kinematics"]
    swim_dir = os.path.dirname(kin)
    if not os.path.exists(os.path.join(swim_dir, "summary.json")) or not os.path.exists(kin):
        return None
    sw = json.load(open(os.path.join(swim_dir, "summary.json")))
    ta = float(sw["scene"]["swimmer"]["actuation_start"])
    freq = float(sw["scene"]["swimmer"]["frequency"])
    with h5py.File(p, "r") as f:
        t = f["observables/rft_along/segment_force/time"][:]
        rft = f["observables/rft_along/segment_force/value"][:]
        dem = f["observables/rft_along/dem_segment_force/value"][:]
    with h5py.File(kin, "r") as f:
        tl = f["observables/swimmer/link_position/time"][:]
        links = f["observables/swimmer/link_position/value"][:]
    idx = np.clip(np.searchsorted(tl, t - 1e-9), 0, len(tl) - 1)
    P = links[idx][:, :, :2]
    # As the rft_along run defines them (src/sandfish/run/rft_run.cpp): the
    # forward axis from the mean segment position's displacement over the
    # window, the head drag along the snout segment's axis, the body thrust
    # the segments' forward force.
    ex = P[-1].mean(axis=0) - P[0].mean(axis=0)
    ex /= np.linalg.norm(ex)
    snout = P[:, -1] - P[:, -2]
    snout /= np.linalg.norm(snout, axis=1)[:, None]
    drag = -(rft[:, -1, :] * snout).sum(axis=1)
    thrust = rft[:, :-1].sum(axis=1) @ ex
    return {"t": t - ta, "freq": freq, "drag": drag, "thrust": thrust, "netx": thrust - drag,
            "rft": rft, "dem": dem, "links": links[idx]}


def swim_window(summary):
    """A swim's frequency and the window its summary averages over: from the
    actuation's start over its whole cycles."""
    sw = summary["scene"]["swimmer"]
    f, ta = float(sw["frequency"]), float(sw["actuation_start"])
    return f, ta, ta + summary["swim"]["whole_cycles"] / f


def power_sd(r):
    """The SD of the total actuator power over the summary's window (the paper's Fig. 12 bars)."""
    p = os.path.join(r["dir"], "run.h5")
    if not os.path.exists(p):
        return 0.0
    _, ta, t1 = swim_window(r["summary"])
    with h5py.File(p, "r") as f:
        t = f["observables/swimmer/joint_power/time"][:]
        P = f["observables/swimmer/joint_power/value"][:].sum(axis=1)
    w = (t >= ta - 1e-9) & (t <= t1 + 1e-9)
    return float(P[w].std()) if w.any() else 0.0


VERDICTS = ["within", "outside", "unresolved", "one bed", "not run", "no paper number",
            "not identified", "denser: larger", "denser: smaller", "no change resolved"]
ITEMS = ["Fig. 3", "Fig. 4", "Fig. 5", "Figs. 6–7", "Fig. 8", "Fig. 9", "Figs. 10–11",
         "Fig. 12 / Table 3", "Table 2 / Fig. 2", "Speed vs A/λ"]


def load_causes(path):
    if not path or not os.path.exists(path):
        return {}
    import yaml
    with open(path) as f:
        return yaml.safe_load(f) or {}


def cost_line(study):
    """Run time so far, the rest by the plan's estimate, and the longest chain of
    runs (what a cluster with a node per run, `--executor slurm`, waits for)."""
    def cost(r):
        return dig(r["summary"], "performance.wall_s") or 0.0 if r["summary"] else \
            r.get("estimated_s", 0.0)
    walls = [cost(r) for r in study.runs if r["summary"]]
    est = sum(cost(r) for r in study.runs if r["summary"] is None)
    by_id = {r["id"]: r for r in study.runs}
    chain = {}

    def longest(r):
        if r["id"] not in chain:
            chain[r["id"]] = cost(r) + max([longest(by_id[q]) for q in r.get("needs", [])
                                            if q in by_id] or [0.0])
        return chain[r["id"]]
    crit = max([longest(r) for r in study.runs] or [0.0])
    return (f"{len(walls)} of {len(study.runs)} runs finished, {sum(walls) / 3600:.1f} h of run "
            f"time on {study.plan['runs'][0].get('threads', '?')} threads; the rest "
            f"≈ {est / 3600:.1f} h by the study's estimate (scaled by each stage's finished runs); "
            f"on Slurm with a node per run the longest chain of runs is ≈ {crit / 3600:.1f} h")


def markdown(rep, study, causes, out):
    rel = os.path.relpath(rep.fig_dir, os.path.dirname(os.path.abspath(out)))
    L = ["# The paper, reproduced: Ding et al. 2012 beside sandfish", "",
         "Written by `scripts/paper_report.py` from the study `scenes/studies/paper.yaml` "
         f"(folder `{os.path.relpath(study.folder)}`); do not edit by hand: edit the script or "
         "docs/paper-causes.yaml and run it again.", "",
         f"- Study: {cost_line(study)}.",
         "- Every number is from the paper beds at the natural pour (interior φ 0.628, "
         "container fill 0.60: the paper's 0.60 in its own measure; docs/physics.md, 'The four "
         "paper beds') unless its row names the denser beds (interior 0.636: the cause test "
         "and the rod at both packings).",
         "- Every swim and rod froze the grains beyond 2 cm of the body or rod "
         "(docs/physics.md, 'Active region'). Measured against every grain "
         "integrated (uniform body, A/λ = 0.22, beds 1 and 2; docs/stability.md, 'At paper "
         "scale'), the swims' 2 cm margin raises head drag by about 10 %, power by about 8 % "
         "and slows the swim by 2 %: absolute swim drags and powers here carry that bias. "
         "How much it shifts a ratio of two runs at the same margin, and the rods, is not "
         "measured.",
         "- Ours: mean ± 95 % interval over the beds (Student t, n − 1 degrees of freedom; n = "
         "the beds finished). Paired rows (tapered against uniform, 0.05 against 0.22) take the "
         "ratio bed by bed. One-bed rows say so.",
         "- Verdicts: **within** (the paper's value, read as a range, meets our interval), "
         "**outside**, **unresolved** (a sign or a difference our interval neither confirms nor "
         "rules out), **one bed** (no interval; not judged), **not run**, **no paper number** "
         "(the paper shows the quantity without a value), **not identified** (a fitted "
         "constant the data do not fix alone: only the head law's C_S γ is, row head_CSg). "
         "A paper value given "
         f"as 'about x' is read as x ± {100 * ABOUT:.0f} %; Table 2's constants as ± 0.005.", ""]
    tally = {k: sum(1 for r in rep.rows if r[5].startswith(k)) for k in VERDICTS}
    L += ["Verdicts: " + ", ".join(f"{k} {v}" for k, v in tally.items() if v) + ".", ""]
    outside = []
    for item in ITEMS:
        f, p = rep.counts.get(item, (0, 0))
        L += [f"## {item}", "", f"Runs finished: {f} of {p}." if p else
              "Runs finished: none (the study has no stage with these runs).", "",
              "| id | quantity | paper | ours | verdict |", "|---|---|---|---|---|"]
        for it, rid, q, paper, ours, v in rep.rows:
            if it == item:
                L.append(f"| `{rid}` | {q} | {paper} | {ours} | {v} |")
                if v.startswith("outside") or v == "not identified":
                    outside.append(rid)
        L.append("")
        for png in rep.figs.get(item, []):
            L += [f"![{item}]({os.path.join(rel, os.path.basename(png))})", ""]
    L += ["## Causes of the rows outside (and of those not identified)", ""]
    if not outside:
        L += ["None so far.", ""]
    for rid in outside:
        L += [f"- `{rid}`: {causes.get(rid, 'not yet explained.')}"]
    return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("study", nargs="?", default="runs/studies/paper")
    ap.add_argument("--out", default="docs/paper.md")
    ap.add_argument("--figures", default="docs/img/paper")
    ap.add_argument("--causes", default="docs/paper-causes.yaml")
    ap.add_argument("--beds", default="runs/studies/paper_beds",
                    help="the study of scenes/studies/paper_beds.yaml (the rod at both packings); "
                         "skipped where absent")
    a = ap.parse_args()
    study = Study(a.study)
    rep = Report(study, a.figures)
    for step in (rep.fig3, rep.fig4, rep.fig5, rep.fig7, rep.fig8, rep.fig9, rep.fig10, rep.fig12,
                 rep.table2, rep.amplitude):
        step()
    has_beds = os.path.exists(os.path.join(a.beds, "plan.json"))
    rep.table2_phi(Study(a.beds) if has_beds else None)
    text = markdown(rep, study, load_causes(a.causes), a.out)
    with open(a.out + ".partial", "w") as f:
        f.write(text)
    os.replace(a.out + ".partial", a.out)
    js = os.path.splitext(a.out)[0] + ".json"
    with open(js + ".partial", "w") as f:
        json.dump({"study": os.path.abspath(study.folder), "runs": rep.counts,
                   "rows": rep.numbers}, f, indent=1, ensure_ascii=False)
    os.replace(js + ".partial", js)
    print(f"{a.out}: {len(rep.rows)} rows, {sum(len(v) for v in rep.figs.values())} figures")


if __name__ == "__main__":
    main()
