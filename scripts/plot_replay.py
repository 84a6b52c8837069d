#!/usr/bin/python3
"""Where the optima do not replay: a map of the replay verdicts of a sweep.

    scripts/plot_replay.py DIR/results.sqlite --theta 6 --out FILE.png [--lcoe DIR/lcoe.csv]

For each feasible plant of the store at pitch limit --theta, over the wind
cases whose solve was optimal, the worst replay verdict on the nonlinear ROM
(docs/ocp.md, "Replay"): consistent < drifted < stalled < diverged. Case 1
(4 m/s) is left out: at every plant its optimum slows the rotor far below
the operating point its linear models are taken at and replays ~4 % above
its optimum (drifted, in the safe direction), which would hide the rest.
One cell per plant (pcolormesh, no interpolation); statically infeasible
designs grey; a star at the least finite LCOE. Reads the store read-only.

The store's economics columns are those of the cost settings of the run that
stored each plant (docs/store-format.md), not of a later recost; --lcoe takes
the star from a sweep's lcoe.csv instead (its rows at --theta), so it marks
the optimum of the cost settings that wrote that file.
"""
import argparse
import csv
import sqlite3
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

RANK = {"consistent": 0, "drifted": 1, "stalled": 2, "diverged": 3}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("store")
    ap.add_argument("--theta", type=float, required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--lcoe", help="the sweep's lcoe.csv: the star at its least finite LCOE")
    a = ap.parse_args()
    try:
        db = sqlite3.connect(f"file:{a.store}?mode=ro", uri=True)
        plants = db.execute(
            "SELECT id, cs_m, cd_m, design_feasible, lcoe_per_MWh FROM plants "
            "WHERE theta_max_deg = ?", (a.theta,)).fetchall()
        solves = db.execute(
            "SELECT s.plant_id, s.wind_case, s.replay_verdict FROM solves s JOIN plants p "
            "ON p.id = s.plant_id WHERE p.theta_max_deg = ? AND s.status = 'optimal' "
            "AND s.wind_case > 1", (a.theta,)).fetchall()
    except sqlite3.Error as e:
        sys.exit(f"{a.store}: {e}")
    if not plants:
        sys.exit(f"{a.store}: no plant at theta {a.theta:g} deg")
    worst = {}
    counts = {v: 0 for v in RANK}
    for pid, _case, verdict in solves:
        if verdict not in RANK:
            continue
        counts[verdict] += 1
        worst[pid] = max(worst.get(pid, 0), RANK[verdict])
    cs = sorted({p[1] for p in plants})
    cd = sorted({p[2] for p in plants})
    grid = np.full((len(cd), len(cs)), np.nan)
    grey = np.full_like(grid, np.nan)
    best = None
    for pid, x, y, feasible, lcoe in plants:
        i, j = cd.index(y), cs.index(x)
        if not feasible:
            grey[i, j] = 1
            continue
        grid[i, j] = worst.get(pid, 0)
        if lcoe is not None and np.isfinite(lcoe) and (best is None or lcoe < best[0]):
            best = (lcoe, x, y)

    if a.lcoe:
        best = least_lcoe(a.lcoe, a.theta)

    def edges(v):
        v = np.asarray(v)
        if len(v) == 1:
            return np.array([v[0] - 0.5, v[0] + 0.5])
        mid = 0.5 * (v[1:] + v[:-1])
        return np.concatenate([[2 * v[0] - mid[0]], mid, [2 * v[-1] - mid[-1]]])

    fig, ax = plt.subplots(figsize=(7.5, 5.5))
    cmap = ListedColormap(["#4daf4a", "#ffd92f", "#ff7f00", "#e41a1c"])
    m = ax.pcolormesh(edges(cs), edges(cd), grid, cmap=cmap, vmin=-0.5, vmax=3.5)
    ax.pcolormesh(edges(cs), edges(cd), grey, cmap=ListedColormap(["#bbbbbb"]))
    bar = fig.colorbar(m, ax=ax, ticks=[0, 1, 2, 3])
    bar.ax.set_yticklabels(list(RANK))
    if best:
        ax.plot(best[1], best[2], "k*", ms=12)
        ax.annotate(f"{best[0]:.2f} $/MWh", (best[1], best[2]), xytext=(6, 6),
                    textcoords="offset points")
    ax.set_xlabel("column spacing c_s [m]")
    ax.set_ylabel("column diameter c_d [m]")
    n = sum(counts.values())
    ax.set_title(f"worst replay verdict of cases 2-11, theta_max {a.theta:g} deg\n"
                 + ", ".join(f"{v} {counts[v]}" for v in RANK) + f" of {n} optimal solves",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"wrote {a.out}")


def least_lcoe(path, theta):
    """(lcoe, cs, cd) of the least finite LCOE of lcoe.csv at theta, or None."""
    best = None
    try:
        with open(path, newline="") as f:
            for row in csv.DictReader(f):
                if abs(float(row["theta_max_deg"]) - theta) > 1e-9 or not row["lcoe_per_MWh"]:
                    continue
                lcoe = float(row["lcoe_per_MWh"])
                if np.isfinite(lcoe) and (best is None or lcoe < best[0]):
                    best = (lcoe, float(row["cs_m"]), float(row["cd_m"]))
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"{path}: {e}")
    return best


if __name__ == "__main__":
    main()
