#!/usr/bin/python3
"""The paper's results beside fowtccd's: docs/reproduction.md and
docs/figures/paper-*.png from the runs of scripts/reproduce-paper.sh.

    scripts/paper_report.py OUT [--grid 16x16] [--docs docs]

OUT is the folder reproduce-paper.sh wrote (out/paper). Every number in the
report is read from a file there, named in the row that quotes it; the
paper's values are the ones printed in its Sec. 4-5 (quoted below in
PAPER). A result whose run is absent (SS2py.mat without ../shared/data) is
written as "n/a" with the reason. The markdown and the PNGs are written to
temporary names and renamed once all are complete.

Needs python3-matplotlib and python3-numpy (Debian's /usr/bin/python3).
"""
import argparse
import csv
import json
import math
import os
import sqlite3
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

# The paper's numbers (Sundarrajan et al., Sec. 5).
PAPER = {
    "nominal_lcoe": 89.30,
    "opt6": (86.27, 36.0, 20.9),
    "capex_min": (4740.7, 36, 6),
    "capex_max": (5407.2, 78, 24),
    "corners": {  # F: (LCOE, c_s, c_d)
        (0.8, 0.8): (84.79, 36.0, 23.6),
        (1.2, 0.8): (86.53, 37.4, 23.3),
        (0.8, 1.2): (85.97, 36.0, 20.9),
        (1.2, 1.2): (87.71, 37.4, 20.9),
    },
    "subproblem_s": 0.74,
    "eleven_cases_s": 8.2,
    "per_theta_h": 8.2,
    "subproblems": 198000,
}
THETAS = [3, 4, 5, 6, 7]
CORNERS = [(0.8, 0.8), (1.2, 0.8), (0.8, 1.2), (1.2, 1.2)]
NA = "n/a"


class InputError(Exception):
    pass


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except ValueError as e:
        raise InputError(f"{path}: not JSON ({e})")


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def num(x, digits=2):
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return NA
    return f"{x:,.{digits}f}"


def design(cs, cd):
    return f"({cs:.1f}, {cd:.1f})"


def optima_by_theta(summary):
    """{theta: optimum dict} of an optimize summary.json (one or several limits)."""
    if summary is None:
        return {}
    return {float(o["theta_max_deg"]): o for o in summary["optimum"]}


class Report:
    def __init__(self, out, grid, docs):
        self.out, self.grid, self.docs = out, grid, docs
        self.figdir = os.path.join(docs, "figures")
        self.tmp = []  # (tmp, final)

    def path(self, *parts):
        return os.path.join(self.out, *parts)

    def rel(self, *parts):
        return "/".join(("out/paper",) + parts)

    def save(self, fig, name):
        final = os.path.join(self.figdir, name)
        tmp = os.path.join(self.figdir, f".{name}.tmp.png")
        fig.savefig(tmp, dpi=110, bbox_inches="tight")
        plt.close(fig)
        self.tmp.append((tmp, final))
        return f"figures/{name}"

    # ---- figures ---------------------------------------------------------
    def fig_weights(self):
        rows = read_csv(self.path("nominal", "default", "cases.csv"))
        w = np.array([float(r["wind_mean_mps"]) for r in rows])
        q = np.array([float(r["weibull_weight"]) for r in rows])
        k, lam = 2.0, 11.28
        x = np.linspace(0, 30, 301)
        pdf = k / lam * (x / lam) ** (k - 1) * np.exp(-(x / lam) ** k)
        fig, ax = plt.subplots(figsize=(6, 3.2))
        ax.plot(x, pdf, "k-", label="Weibull pdf, k = 2, λ = 11.28 m/s")
        ax.bar(w, q / 2, width=0.8, alpha=0.5, label="case weight / 2 m/s (trapezoid)")
        ax.set_xlabel("wind speed [m/s]")
        ax.set_ylabel("pdf [s/m]")
        ax.legend(fontsize=8)
        ax.set_title("Case weights (paper Fig. DLC weights)")
        return self.save(fig, "paper-case-weights.png")

    def fig_winds(self):
        fig, axes = plt.subplots(1, 2, figsize=(11, 3.4), sharey=True)
        for c in range(1, 12):
            rows = read_csv(self.path("wind", str(c), "wind.csv"))
            t = np.array([float(r["t_s"]) for r in rows])
            v = np.array([float(r["wind_mps"]) for r in rows])
            axes[(c + 1) % 2].plot(t, v, lw=0.6, label=f"case {c}")
        for ax, title in zip(axes, ["cases 1, 3, ..., 11", "cases 2, 4, ..., 10"]):
            ax.set_xlabel("t [s]")
            ax.set_title(title)
            ax.legend(fontsize=7, ncol=2)
        axes[0].set_ylabel("rotor-effective wind [m/s]")
        return self.save(fig, "paper-wind-profiles.png")

    def fig_validation(self):
        rows = [r for r in read_csv(self.path("validate-rom", "hinf.csv")) if r["training"] == "0"]
        fig, ax = plt.subplots(figsize=(6, 3.4))
        for ch in sorted({r["channel"] for r in rows}):
            pts = [(float(r["wind_mps"]), float(r["hinf_rel"])) for r in rows if r["channel"] == ch]
            pts.sort()
            ax.semilogy([p[0] for p in pts], [max(p[1], 1e-12) for p in pts], "o-", ms=3, label=ch)
        ax.set_xlabel("validation wind (left out of the LPV model) [m/s]")
        ax.set_ylabel("relative H∞ error")
        ax.set_title("LPV validation, fowtccd's ROM (paper Fig. H∞ error)")
        ax.legend(fontsize=7)
        return self.save(fig, "paper-lpv-validation.png")

    def fig_transfer(self):
        rows = read_csv(self.path("validate-rom", "transfer_functions.csv"))
        ch = "gen_speed_radps/blade_pitch_rad"  # the paper's channel
        fig, axes = plt.subplots(1, 2, figsize=(11, 3.4))
        for ax, w in zip(axes, [12.0, 22.0]):
            pts = [r for r in rows if float(r["wind_mps"]) == w and r["channel"] == ch]
            om = [float(r["omega_radps"]) for r in pts]
            ax.loglog(om, [float(r["mag_true"]) for r in pts], "k-", label="linearized at this wind")
            ax.loglog(om, [float(r["mag_lpv"]) for r in pts], "r--",
                      label="LPV without this wind")
            ax.set_title(f"{ch}, w = {w:g} m/s", fontsize=9)
            ax.set_xlabel("ω [rad/s]")
            ax.legend(fontsize=7)
        axes[0].set_ylabel("|G(jω)|")
        fig.suptitle("Transfer functions at left-out winds, fowtccd's ROM (paper Fig. TF comparisons)")
        return self.save(fig, "paper-transfer-functions.png")

    def fig_case7(self):
        rows = read_csv(self.path("nominal-case7-theta4", "trajectory.csv"))
        col = lambda k: np.array([float(r[k]) for r in rows])  # noqa: E731
        t = col("t_s")
        fig, axes = plt.subplots(2, 2, figsize=(11, 5.5), sharex=True)
        axes[0, 0].plot(t, col("gen_speed_radps"))
        axes[0, 0].axhline(0.785, color="r", ls="--", lw=0.8)
        axes[0, 0].set_ylabel("ω_g [rad/s]")
        axes[0, 1].plot(t, np.degrees(col("platform_pitch_rad")))
        axes[0, 1].axhline(4, color="r", ls="--", lw=0.8)
        axes[0, 1].set_ylabel("Θ_p [deg]")
        axes[1, 0].plot(t, col("blade_pitch_rad"), label="β [rad]")
        axes[1, 0].plot(t, col("gen_torque_Nm") / 19.8e6 * 0.3948, label="τ_g / τ_max x 0.3948")
        axes[1, 0].legend(fontsize=7)
        axes[1, 0].set_ylabel("controls")
        axes[1, 1].plot(t, col("power_W") / 1e6, label="power [MW]")
        axes[1, 1].plot(t, col("twr_bs_fxt_N") / 1e6, label="tower-base shear F_s [MN]")
        axes[1, 1].axhline(5, color="r", ls="--", lw=0.8)
        axes[1, 1].legend(fontsize=7)
        for ax in axes[1]:
            ax.set_xlabel("t [s]")
        fig.suptitle("Nominal plant, case 7, ω_max,1 = 0.785 rad/s, Θ_p ≤ 4° (paper Fig. OC results)")
        return self.save(fig, "paper-nominal-case7.png")

    def fig_schedule(self):
        trim = read_csv(self.path("trim", "operating_points.csv"))
        tw = np.array([float(r["wind_mps"]) for r in trim])
        keys = [("power_W", 1e-6, "power [MW]"), ("blade_pitch_rad", 1, "β [rad]"),
                ("gen_torque_Nm", 1e-6, "τ_g [MN m]"), ("gen_speed_radps", 1, "ω_g [rad/s]")]
        fig, axes = plt.subplots(1, 4, figsize=(14, 3.2))
        for ax, (k, s, label) in zip(axes, keys):
            tk = "rotor_speed_radps" if k == "gen_speed_radps" else k
            ax.plot(tw, np.array([float(r[tk]) for r in trim]) * s, "k-", label="operating schedule")
            w, m, lo, hi = [], [], [], []
            for c in range(1, 12):
                f = self.path("nominal-omega2", str(c), "trajectory.csv")
                if not os.path.exists(f):
                    continue
                rows = read_csv(f)
                x = np.array([float(r[k]) for r in rows]) * s
                w.append(np.mean([float(r["wind_mps"]) for r in rows]))
                m.append(x.mean()), lo.append(x.min()), hi.append(x.max())
            ax.errorbar(w, m, yerr=[np.subtract(m, lo), np.subtract(hi, m)], fmt="o", ms=4,
                        capsize=2, label="optimal: mean, min-max")
            ax.set_xlabel("wind [m/s]")
            ax.set_ylabel(label)
        axes[0].legend(fontsize=7)
        fig.suptitle("Open-loop optimum vs the operating schedule, nominal plant, ω_max,2, 6° "
                     "(paper Fig. LPV vs schedule)")
        return self.save(fig, "paper-lpv-vs-schedule.png")

    def sweep_rows(self, name):
        return read_csv(self.path(name, "lcoe.csv"))

    def grid_map(self, rows, key, theta):
        rows = [r for r in rows if float(r["theta_max_deg"]) == theta]
        cs = sorted({float(r["cs_m"]) for r in rows})
        cd = sorted({float(r["cd_m"]) for r in rows})
        z = np.full((len(cd), len(cs)), np.nan)
        for r in rows:
            v = r[key]
            try:
                v = float(v)
            except ValueError:
                continue
            if math.isfinite(v):
                z[cd.index(float(r["cd_m"])), cs.index(float(r["cs_m"]))] = v
        return np.array(cs), np.array(cd), z

    def draw(self, ax, cs, cd, z, title, label, star=None, clip=None):
        zz = z if clip is None else np.where(z > clip, clip, z)
        m = ax.pcolormesh(cs, cd, zz, shading="nearest")
        plt.colorbar(m, ax=ax, label=label)
        if star is not None:
            ax.plot(*star, "r*", ms=12)
        ax.plot(51.75, 12.5, "wo", ms=5, mec="k")
        ax.plot(36.0, 20.9, "ks", ms=5, mfc="none")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel("c_s [m]")
        ax.set_ylabel("c_d [m]")

    def fig_maps(self, key, label, name, title, rows, thetas, clip_pct=None):
        fig, axes = plt.subplots(1, len(thetas), figsize=(4.8 * len(thetas), 3.8), squeeze=False,
                                 constrained_layout=True)
        for ax, th in zip(axes[0], thetas):
            cs, cd, z = self.grid_map(rows, key, th)
            clip = np.nanpercentile(z, clip_pct) if clip_pct and np.isfinite(z).any() else None
            star = None
            if key == "lcoe_per_MWh" and np.isfinite(z).any():
                i = np.nanargmin(z)
                star = (cs[i % len(cs)], cd[i // len(cs)])
            self.draw(ax, cs, cd, z, f"Θ_p ≤ {th}°", label, star, clip)
        fig.suptitle(title + " (white dot: nominal plant; square: the paper's optimum)")
        return self.save(fig, name)

    def case_power_rows(self, store, case, thetas):
        db = sqlite3.connect(f"file:{store}?mode=ro", uri=True)
        q = ("SELECT cs_m, cd_m, theta_max_deg, status, avg_power_W FROM solve_rows "
             "WHERE wind_case = ?")
        rows = []
        for cs, cd, th, st, p in db.execute(q, (case,)):
            if th in thetas:
                rows.append({"cs_m": cs, "cd_m": cd, "theta_max_deg": th,
                             "p": (p / 1e6 if st == "optimal" and p is not None else "")})
        db.close()
        return rows

    # ---- the report -------------------------------------------------------
    def write(self):
        os.makedirs(self.figdir, exist_ok=True)
        figs = {}
        figs["weights"] = self.fig_weights()
        figs["winds"] = self.fig_winds()
        figs["validation"] = self.fig_validation()
        figs["transfer"] = self.fig_transfer()
        figs["case7"] = self.fig_case7()
        figs["schedule"] = self.fig_schedule()
        sd = self.sweep_rows("sweep-default")
        figs["capex"] = self.fig_maps("capex_per_kW", "$/kW", "paper-capex.png",
                                      "Capital cost, paper_table", sd, [6])
        figs["aep"] = self.fig_maps("aep_MWh", "MWh", "paper-aep.png", "AEP", sd, THETAS)
        figs["lcoe"] = self.fig_maps("lcoe_per_MWh", "$/MWh", "paper-lcoe.png", "LCOE", sd,
                                     THETAS, clip_pct=90)
        figs["infeasible"] = self.fig_maps("n_infeasible_cases", "cases", "paper-infeasible-cases.png",
                                           "Infeasible wind cases", sd, [3, 6])
        p7 = self.case_power_rows(self.path("sweep-default", "results.sqlite"), 7, [3.0, 5.0, 6.0])
        figs["case7map"] = self.fig_maps("p", "MW", "paper-case7-power.png",
                                         "Average power of case 7", p7, [3, 5, 6])
        corner_rows = []
        for f in CORNERS:
            for r in read_csv(self.path(f"sweep-default-F{f[0]},{f[1]}.csv")):
                r = dict(r)
                r["theta_max_deg"] = str(CORNERS.index(f))
                corner_rows.append(r)
        figs["corners"] = self.fig_maps("lcoe_per_MWh", "$/MWh", "paper-cost-corners.png",
                                        "LCOE at 6° for F = (0.8, 0.8), (1.2, 0.8), (0.8, 1.2), "
                                        "(1.2, 1.2) (panels 0-3)", corner_rows, [0, 1, 2, 3],
                                        clip_pct=90)
        sp = self.sweep_rows("sweep-paper")
        figs["paper_lcoe"] = self.fig_maps("lcoe_per_MWh", "$/MWh", "paper-lcoe-paper-switches.png",
                                           "LCOE with the paper's switches", sp, [6], clip_pct=90)
        text = self.markdown(figs)
        md = os.path.join(self.docs, "reproduction.md")
        with open(md + ".tmp", "w") as f:
            f.write(text)
        self.tmp.append((md + ".tmp", md))
        for tmp, final in self.tmp:
            os.replace(tmp, final)
        print(f"{md}: written; {len(self.tmp) - 1} figures in {self.figdir}")

    def nominal(self, variant, place="nominal"):
        return load_json(self.path(place, variant, "summary.json"))

    def ss2py(self, tf):
        """(mean powers, AEP, LCOE) of the 11 SS2py.mat solves, weighted like evaluate."""
        cases = read_csv(self.path("nominal", "paper", "cases.csv"))
        sums = [load_json(self.path(f"ss2py-{tf}", str(c), "summary.json")) for c in range(1, 12)]
        if any(s is None for s in sums):
            return None
        s_paper = self.nominal("paper")
        # AEP = (1 - wake loss) 8.76 h/yr x sum_i weight_i P_i (core/economics/aep.h),
        # checked against evaluate's own AEP on the ROM's cases first.
        def aep(powers):
            return (1 - 0.15) * 8760 * sum(float(c["weibull_weight"]) * p / 1e6
                                          for c, p in zip(cases, powers))
        rom = [float(c["avg_power_W"]) if c["status"] == "optimal" else 0.0 for c in cases]
        if abs(aep(rom) / s_paper["aep_MWh"] - 1) > 1e-9:
            raise InputError("the report's AEP does not reproduce evaluate's: "
                             f"{aep(rom)} vs {s_paper['aep_MWh']} MWh")
        p = [s["avg_power_W"] if s["status"] == "optimal" else 0.0 for s in sums]
        a = aep(p)
        capex = s_paper["capex_per_kW"]
        lcoe = (0.056 * capex + s_paper["opex_per_kW_yr"]) * 15000 / a
        return {"aep_MWh": a, "lcoe_per_MWh": lcoe, "capex_per_kW": capex,
                "n_infeasible_cases": sum(s["status"] != "optimal" for s in sums),
                "above": sum(bool(s.get("above_ceiling")) for s in sums)}

    def markdown(self, figs):
        L = []
        add = L.append
        d, p = self.nominal("default"), self.nominal("paper")
        ssr, ssk = self.ss2py("remove"), self.ss2py("keep")
        od = optima_by_theta(load_json(self.path("optimize-default", "summary.json")))
        op = optima_by_theta(load_json(self.path("optimize-paper", "summary.json")))
        add("# Reproducing the paper: every result beside fowtccd's, with its cause\n")
        add("Generated by `bash scripts/reproduce-paper.sh` (scripts/paper_report.py) from the runs in "
            "`out/paper/`; do not edit by hand. Columns: the paper's value (Sundarrajan et al., "
            "Sec. 5); **fowtccd** with its defaults (data/iea15-volturnus-s.yaml: the paper's cost "
            "table, hydrostatics from the geometry, ω_max,1 = 0.785 rad/s, the paper's output "
            "bounds); **paper switches** (data/paper-pipeline.yaml: what the authors' pipeline did: "
            "the nominal platform's WAMIT hydrostatic stiffness at every design, ω_max,2 = 0.9424 "
            "rad/s, no output bounds); **SS2py.mat**: the authors' own OpenFAST linear models of "
            "the nominal plant with the paper switches, opened (the generator-torque law removed, "
            "fowtccd's default) / as shipped. Wind cases 4, 6, ..., 24 m/s, Θ_p ≤ 6° unless said.\n")
        steps = self.path("steps.tsv")
        if os.path.exists(steps):
            with open(steps) as f:
                secs = [int(l.rsplit("\t", 1)[1]) for l in f if "\t" in l]
            add(f"The runs behind these numbers took {sum(secs) / 60:.1f} min of steps "
                f"({len(secs)} steps, `out/paper/steps.tsv`; build not included); a rerun over "
                "finished runs redoes nothing but this report.\n")
        add("## The nominal plant (51.75, 12.5) m\n")
        add("| result | paper | fowtccd | paper switches | SS2py.mat opened / as shipped | cause (measured) |")
        add("|---|---|---|---|---|---|")
        ss = lambda k, g=2: (f"{num(ssr[k], g)} / {num(ssk[k], g)}" if ssr and ssk  # noqa: E731
                             else "n/a (no ../shared/data)")
        ladder = {v: self.nominal(v) for v in ["default", "steel_mass", "nominal_hydrostatics",
                                               "nominal_hydrostatics_omega2", "paper",
                                               "paper_geometric", "paper_trapezoid_normalized",
                                               "paper_pdf_normalized"]}
        L_ = {v: s_["lcoe_per_MWh"] for v, s_ in ladder.items()}
        cause = (f"ω_max,1 → ω_max,2 {L_['nominal_hydrostatics_omega2'] - L_['nominal_hydrostatics']:+.2f} "
                 "(the 22 and 24 m/s cases become feasible, rated cases reach 16-18 MW); nominal "
                 f"hydrostatics {L_['nominal_hydrostatics'] - L_['default']:+.2f}; no output bounds "
                 f"{L_['paper'] - L_['nominal_hydrostatics_omega2']:+.2f}; cost table vs steel line "
                 f"{L_['default'] - L_['steel_mass']:+.2f}")
        if ssr and ssk:
            cause += (f"; the torque law left in the shipped OpenFAST models "
                      f"{ssk['lcoe_per_MWh'] - ssr['lcoe_per_MWh']:+.2f} (SS2py.mat as shipped vs "
                      f"opened, {ssk['above']} cases above the rotor's power ceiling)")
        cause += (f". Left: {p['lcoe_per_MWh'] - PAPER['nominal_lcoe']:+.2f} with the paper "
                  "switches, not attributed (the paper's case list, seeds and solutions are not given)")
        add(f"| LCOE [$/MWh] | {PAPER['nominal_lcoe']:.2f} | {num(d['lcoe_per_MWh'])} | "
            f"{num(p['lcoe_per_MWh'])} | {ss('lcoe_per_MWh')} | {cause} |")
        add(f"| AEP [MWh] | not given | {num(d['aep_MWh'], 0)} | {num(p['aep_MWh'], 0)} | "
            f"{ss('aep_MWh', 0)} | as LCOE |")
        add(f"| capital cost [$/kW] | not given | {num(d['capex_per_kW'], 1)} | "
            f"{num(p['capex_per_kW'], 1)} | the same | the paper's table, bilinear between nodes |")
        add(f"| infeasible cases of 11 | none named | {d['n_infeasible_cases']} | "
            f"{p['n_infeasible_cases']} | "
            + (f"{ssr['n_infeasible_cases']} / {ssk['n_infeasible_cases']}" if ssr and ssk else NA)
            + " | ω_max,1 = 0.785 rad/s is below the rated speed 0.7917: the 22 and 24 m/s cases "
            "cannot hold it with β ≤ 0.3948 rad (FORMULATION.md; an independent LP agrees) |")
        add("")
        add("The ladder (`out/paper/nominal/<variant>/summary.json`, one `fowtccd evaluate` each; "
            "each row changes one thing of the row above; steel_mass changes the default's cost "
            "model alone, and each paper_* row one thing of paper):\n")
        add("| variant | study file | LCOE [$/MWh] | AEP [MWh] | capex [$/kW] | infeasible cases |")
        add("|---|---|---|---|---|---|")
        files = {"default": "data/iea15-volturnus-s.yaml", "paper": "data/paper-pipeline.yaml"}
        for v, s in ladder.items():
            f = files.get(v, f"out/paper/configs/{v}.yaml")
            add(f"| {v} | `{f}` | {num(s['lcoe_per_MWh'])} | {num(s['aep_MWh'], 0)} | "
                f"{num(s['capex_per_kW'], 1)} | {s['n_infeasible_cases']} |")
        add("\nThe AEP weighting alone moves LCOE by "
            f"{num(ladder['paper']['lcoe_per_MWh'] - ladder['paper_pdf_normalized']['lcoe_per_MWh'])} "
            "$/MWh (trapezoid, the authors' code, covers only the 4-24 m/s mass of the Weibull "
            "pdf; the normalized weightings do not: core/economics/aep.h).\n")
        add("## The LPV models (Sec. 4)\n")
        add("`fowtccd validate-lpv` (`out/paper/validate-rom`, `out/paper/validate-ss2py`): the LPV "
            "model trained on every other wind, its H∞ error at the winds left out.\n")
        add("| result | paper (OpenFAST models) | fowtccd's ROM | SS2py.mat, opened |")
        add("|---|---|---|---|")
        vr = load_json(self.path("validate-rom", "summary.json"))
        vs = load_json(self.path("validate-ss2py", "summary.json"))
        for ch in ["gen_speed_radps/blade_pitch_rad", "platform_pitch_rad/blade_pitch_rad"]:
            def worst(v):
                if not v:
                    return "n/a (no ../shared/data)"
                h = v["hinf_by_channel"][ch]
                return (f"at {h['worst_wind_mps']:g} m/s: {h['max_hinf_err_db']:.2f} dB, "
                        f"{100 * h['max_hinf_rel']:.0f} % of the channel's norm")
            pv = ("largest at 12 m/s, close at 22 m/s" if ch.startswith("gen_speed")
                  else "not given")
            add(f"| largest H∞ error, {ch} | {pv} | {worst(vr)} | {worst(vs)} |")
        add("\nThe errors peak near rated wind, where the schedule changes region, at the "
            "left-out wind nearest to it on each model's own wind grid (the paper's grid of "
            "left-out winds is not given).\n")
        add("## One subproblem: the nominal plant, case 7, ω_max,1, Θ_p ≤ 4°\n")
        t = read_csv(self.path("nominal-case7-theta4", "trajectory.csv"))
        c7 = load_json(self.path("nominal-case7-theta4", "summary.json"))
        after = [r for r in t if float(r["t_s"]) >= 10]  # bounds hold from bounds_start_s
        mx = lambda k: max(float(r[k]) for r in after)  # noqa: E731
        add("| result | paper | fowtccd (`out/paper/nominal-case7-theta4`) |")
        add("|---|---|---|")
        add(f"| case 7 mean wind | 14 m/s | {c7['wind_mean_mps']:.1f} m/s (the shipped case list "
            "4, 6, ..., 24; the paper's list is not given) |")
        add(f"| status | constraints satisfied | {c7['status']}, max violation "
            f"{c7['max_violation']:.1e}; replay on the nonlinear model: {c7['replay']['verdict']} |")
        add(f"| max platform pitch | ≤ 4° | {math.degrees(mx('platform_pitch_rad')):.2f}° |")
        add(f"| max tower-base shear | ≤ 5,000 kN | {mx('twr_bs_fxt_N') / 1e3:,.0f} kN |")
        add(f"| max generator speed | ≤ 0.7850 rad/s | {mx('gen_speed_radps'):.4f} rad/s |")
        add(f"| mean power | not given | {c7['avg_power_W'] / 1e6:.2f} MW |")
        add(f"| solve time | 0.74 s average (DTQP, AMD 3970X) | {c7['solve_time_s']:.2f} s "
            "(Ceres, this machine) |\n")
        db = sqlite3.connect("file:" + self.path("sweep-default", "results.sqlite") + "?mode=ro",
                             uri=True)
        n_solves, t_solves = db.execute("SELECT count(*), sum(solve_time_s) FROM solves").fetchone()
        db.close()
        add("## Computational time\n")
        add("| result | paper (DTQP in MATLAB, AMD 3970X, 32 cores) | fowtccd (this machine) |")
        add("|---|---|---|")
        add(f"| one subproblem, average | 0.74 s | {t_solves / max(n_solves, 1):.2f} s over the "
            f"{n_solves:,} solves of the map sweep (`out/paper/sweep-default/results.sqlite`, "
            "table solves), one thread each |")
        add(f"| the 11 cases of one plant | 8.2 s in parallel | {d['elapsed_s']:.1f} s on 2 threads "
            "(`out/paper/nominal/default`, the replays included) |")
        add("| one pitch limit, 60 x 60 plants | 8.2 h | 21.5 min on 2 cores "
            "([dense-sweep.md](dense-sweep.md)); `optimize` needs 13-15 plants instead of 3,600 "
            "([optimize.md](optimize.md)) |")
        add("| the linear models of the 7 x 7 plant grid | ~90 h (OpenFAST via WEIS) | "
            "seconds (`fowtccd linearize`, the ROM) |\n")
        add("## The optimum per pitch limit\n")
        add("`fowtccd optimize --theta-max-deg=3,4,5,6,7` (`out/paper/optimize-default`, "
            "`out/paper/optimize-paper`). The paper gives the 6° optimum and says the optima of "
            "the other limits lie near it.\n")
        add("| Θ_p,max | paper | fowtccd | paper switches |")
        add("|---|---|---|---|")
        for th in THETAS:
            def cell(o):
                o = o.get(float(th))
                if not o or o.get("cs_m") is None:
                    return NA
                return f"{num(o['lcoe_per_MWh'])} at {design(o['cs_m'], o['cd_m'])}"
            pv = (f"{PAPER['opt6'][0]:.2f} at {design(*PAPER['opt6'][1:])}" if th == 6
                  else "near (36.0, 20.9)")
            add(f"| {th}° | {pv} | {cell(od)} | {cell(op)} |")
        og = optima_by_theta(load_json(self.path("optimize-paper_geometric", "summary.json")))
        g6 = og.get(6.0)
        sw = load_json(self.path("paper-switch-optimum-geometric", "summary.json"))
        o6 = op.get(6.0)
        if g6 and o6 and sw:
            verdict = (f"LCOE {num(sw['lcoe_per_MWh'])} $/MWh" if sw["feasible"]
                       else f"not a design: {sw['reason']}")
            add(f"\nWhy the paper switches move the optimum to thin columns: the nominal hull's "
                f"WAMIT stiffness makes every column diameter stable, and the cost table is "
                f"cheapest at small c_d. With the same switches but hydrostatics from the geometry "
                f"(`out/paper/configs/paper_geometric.yaml`) the 6° optimum is "
                f"{num(g6['lcoe_per_MWh'])} at {design(g6['cs_m'], g6['cd_m'])} "
                f"(`out/paper/optimize-paper_geometric`), and the paper-switch optimum "
                f"{design(o6['cs_m'], o6['cd_m'])} itself gives {verdict} "
                f"(`out/paper/paper-switch-optimum-geometric`).\n")
        po = {v: self.nominal(v, "paper-optimum") for v in ["default", "paper"]}
        add(f"\nThe paper's optimum (36.0, 20.9) m evaluated by fowtccd: "
            f"{num(po['default']['lcoe_per_MWh'])} $/MWh with the defaults "
            f"({po['default']['n_infeasible_cases']} infeasible cases), "
            f"{num(po['paper']['lcoe_per_MWh'])} with the paper switches "
            f"({po['paper']['n_infeasible_cases']}) (`out/paper/paper-optimum/`).\n")
        add("## The cost-factor corners at 6°\n")
        add("| F = (F_s, F_d) | paper | fowtccd | paper switches |")
        add("|---|---|---|---|")
        for f in CORNERS:
            pv = PAPER["corners"][f]
            cells = []
            for s in ["default", "paper"]:
                o = optima_by_theta(load_json(self.path(f"optimize-{s}-F{f[0]},{f[1]}",
                                                        "summary.json"))).get(6.0)
                cells.append(NA if not o or o.get("cs_m") is None else
                             f"{num(o['lcoe_per_MWh'])} at {design(o['cs_m'], o['cd_m'])}")
            add(f"| ({f[0]}, {f[1]}) | {pv[0]:.2f} at {design(pv[1], pv[2])} | {cells[0]} | {cells[1]} |")
        add("\nF scales what c_s and c_d add over the cheapest design (core/economics/capital_cost.h); "
            "the paper's table is separable to 0.2504 $/kW at most over its nodes, so the split is the "
            "paper's.\n")
        add("## The capital cost\n")
        add(f"| result | paper | fowtccd (paper_table) | steel_mass |")
        add("|---|---|---|---|")
        add(f"| minimum, at (36, 6) m | {PAPER['capex_min'][0]:,.1f} | from the table | 4,740.7 by construction |")
        add(f"| maximum, at (78, 24) m | {PAPER['capex_max'][0]:,.1f} | from the table | 5,407.2 by construction |")
        add(f"| nominal plant | not given | {num(d['capex_per_kW'], 1)} | "
            f"{num(ladder['steel_mass']['capex_per_kW'], 1)} |")
        add("\n\"The capital cost increases monotonically\" (paper): the table does not quite: it falls "
            "by ~3 $/kW from c_d = 9.10 to 9.72 m at every c_s (data/paper_capital_cost.txt).\n")
        add("## Figures\n")
        names = [("weights", "Case weights"), ("winds", "The 11 wind profiles"),
                 ("validation", "LPV validation: relative H∞ error at the left-out winds"),
                 ("transfer", "Transfer functions at 12 and 22 m/s (left out of the LPV model)"),
                 ("case7", "Nominal plant, case 7, ω_max,1, Θ_p ≤ 4°"),
                 ("schedule", "Open-loop optimum vs the operating schedule (ω_max,2, 6°)"),
                 ("case7map", "Average power of case 7 over the plant space"),
                 ("infeasible", "Infeasible cases over the plant space"),
                 ("capex", "Capital cost"), ("aep", "AEP per pitch limit"),
                 ("lcoe", "LCOE per pitch limit"), ("corners", "LCOE at the four cost-factor corners"),
                 ("paper_lcoe", "LCOE at 6° with the paper's switches")]
        for k, title in names:
            add(f"**{title}** ({self.grid} grid where a map)\n\n![{title}]({figs[k]})\n")
        add("## What is not reproduced\n")
        add("- The case list: the paper calls case 7 a 14 m/s case; the shipped list 4, 6, ..., 24 "
            "makes it 16 m/s (the paper gives no list; FORMULATION.md).\n")
        return "\n".join(L) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--grid", default="16x16")
    ap.add_argument("--docs", default="docs")
    a = ap.parse_args()
    r = Report(a.out, a.grid, a.docs)
    try:
        r.write()
    except (InputError, FileNotFoundError, KeyError) as e:
        for tmp, _ in r.tmp:
            if os.path.exists(tmp):
                os.remove(tmp)
        sys.exit(f"paper_report: {e}")


if __name__ == "__main__":
    main()
