#!/usr/bin/python3
"""Map of a `fowtccd optimize` run: the surrogate's LCOE over (c_s, c_d)
with the evaluated plants and the path to the optimum.

    scripts/plot_optimize.py DIR

Reads from DIR (written by `fowtccd optimize --plot`):

    history.csv        iteration,cs_m,cd_m,lcoe_per_MWh,feasible,predicted_lcoe,
                       predicted_sd,expected_improvement,n_infeasible_cases
                       (one row per plant)
    surrogate_map.csv  cs_m,cd_m,predicted_lcoe,admissible (a full lattice)
    stored_plants.csv  cs_m,cd_m,feasible,lcoe_per_MWh     (every stored plant)

and writes DIR/optimize_map.png. After a run over several pitch limits
(`--theta-max-deg=T1,T2,...`) each of the three files ends in a
theta_max_deg column, and the script writes one map per limit,
DIR/optimize_map_theta<T>.png (T as in the sweep's maps: 6, 5.5), from that
limit's rows.

Each map: left, the surrogate's predicted LCOE
(pcolormesh over the lattice; inadmissible designs, i.e. statically
unstable or untrimmable, blank); right, when the store holds a dense
grid (the stored plants on the c_s and c_d values that occur >= 3 times
and >= half as often as the most frequent, if they form a full grid of
>= 3 x 3: a sweep's), that grid's computed LCOE on the
same colour scale; else the other stored plants as grey points. On both: the initial design (squares),
the infill points (dots, numbered by iteration), the incumbent's path (the
evaluated plants that improved the best LCOE, joined in order) and the
optimum (a star). Colours are clipped at the 90th percentile of the finite
values so the cliff of an infeasible wind case does not wash out the rest.

Bad input (a missing file, a wrong header, a malformed value) gives a
one-line error naming file:line and exit code 1, and no PNG (it is rendered
to a temporary name and renamed when complete).

Needs python3-matplotlib and python3-numpy (Debian's /usr/bin/python3).
"""
import csv
import math
import os
import sys

HEADERS = {
    "history.csv": ["iteration", "cs_m", "cd_m", "lcoe_per_MWh", "feasible",
                    "predicted_lcoe", "predicted_sd", "expected_improvement",
                    "n_infeasible_cases"],
    "surrogate_map.csv": ["cs_m", "cd_m", "predicted_lcoe", "admissible"],
    "stored_plants.csv": ["cs_m", "cd_m", "feasible", "lcoe_per_MWh"],
}


class InputError(Exception):
    """One-line message for the user; exit code 1."""


def number(text, where):
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        raise InputError(f"{where}: expected a number, got '{text}'")


def read(dir_, name, with_theta):
    """The rows of DIR/name as numbers; with_theta: the header ends in
    theta_max_deg (a run over several pitch limits), None: either."""
    path = os.path.join(dir_, name)
    try:
        with open(path, newline="") as f:
            rows = list(csv.reader(f))
    except OSError as e:
        raise InputError(f"{path}: cannot read: {e.strerror}")
    plain, limits = HEADERS[name], HEADERS[name] + ["theta_max_deg"]
    headers = {None: [plain, limits], False: [plain], True: [limits]}[with_theta]
    if not rows or rows[0] not in headers:
        raise InputError(f"{path}:1: expected the header "
                         + " or ".join(",".join(h) for h in headers))
    header = rows[0]
    out = []
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise InputError(f"{path}:{i}: expected {len(header)} fields")
        out.append([number(v, f"{path}:{i}") for v in row])
    return out, header == limits


def format_theta(theta):
    """6.0 -> '6', 5.5 -> '5.5' (as scripts/plot_sweep.py's file names)."""
    text = f"{theta:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("", "-0") else text


def edges(values):
    v = sorted(values)
    if len(v) == 1:
        return [v[0] - 0.5, v[0] + 0.5]
    mid = [(a + b) / 2 for a, b in zip(v, v[1:])]
    return [v[0] - (mid[0] - v[0])] + mid + [v[-1] + (v[-1] - mid[-1])]


def grid(points):
    """points: (cs, cd, value); a full grid -> (xs, ys, Z) else None."""
    xs = sorted({p[0] for p in points})
    ys = sorted({p[1] for p in points})
    if len(xs) < 3 or len(ys) < 3 or len(xs) * len(ys) != len(points):
        return None
    at = {(p[0], p[1]): p[2] for p in points}
    Z = [[at.get((x, y), math.nan) for x in xs] for y in ys]
    return xs, ys, Z


def main(argv):
    if len(argv) != 2:
        raise InputError("usage: plot_optimize.py DIR")
    dir_ = argv[1]
    history, limits = read(dir_, "history.csv", None)
    lattice, _ = read(dir_, "surrogate_map.csv", limits)
    stored, _ = read(dir_, "stored_plants.csv", limits)
    if not limits:
        draw(dir_, history, lattice, stored, "optimize_map.png", "")
        return
    # One map per pitch limit, in history.csv's order; each limit's rows
    # without their theta_max_deg field.
    thetas = []
    for r in history:
        if r[-1] not in thetas:
            thetas.append(r[-1])
    for theta in thetas:
        pick = lambda rows: [r[:-1] for r in rows if r[-1] == theta]
        name = format_theta(theta)
        draw(dir_, pick(history), pick(lattice), pick(stored),
             f"optimize_map_theta{name}.png", f", theta {name} deg")


def draw(dir_, history, lattice, stored, png, what):
    """DIR/png from one optimization's rows; `what` ends each panel title."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    surf = grid([(r[0], r[1], r[2] if r[3] == 1 else math.nan) for r in lattice])
    if surf is None:
        raise InputError(f"{os.path.join(dir_, 'surrogate_map.csv')}: not a full lattice{what}")
    # The dense grid: the stored plants on the c_s and c_d values that occur
    # at least 3 times and at least half as often as the most frequent one
    # (a sweep's axes), if they form a full grid.
    def most_common(values):
        counts = {}
        for v in values:
            counts[v] = counts.get(v, 0) + 1
        top = max(counts.values())
        return {v for v, c in counts.items() if c >= 3 and 2 * c >= top}
    dense = None
    if stored:
        xs_top = most_common([r[0] for r in stored])
        ys_top = most_common([r[1] for r in stored])
        dense = grid([(r[0], r[1], r[3]) for r in stored
                      if r[0] in xs_top and r[1] in ys_top])
    evaluated = {(r[1], r[2]) for r in history}
    others = [(r[0], r[1]) for r in stored if (r[0], r[1]) not in evaluated]

    finite = [v for row in surf[2] for v in row if math.isfinite(v)]
    finite += [r[3] for r in history if math.isfinite(r[3])]
    if not finite:
        raise InputError(f"no finite LCOE to draw{what}")
    vmin, vmax = min(finite), float(np.percentile(finite, 90))
    if not vmax > vmin:
        vmax = vmin + 1

    panels = 2 if dense else 1
    fig, axes = plt.subplots(1, panels, figsize=(6.4 * panels, 5.2), squeeze=False)
    titles = ["surrogate LCOE [$/MWh]", "sweep LCOE [$/MWh] (computed)"]
    maps = [surf] + ([dense] if dense else [])
    best, path = math.inf, []
    for r in history:
        if math.isfinite(r[3]) and r[3] < best:
            best = r[3]
            path.append((r[1], r[2], r[3]))
    for ax, m, title in zip(axes[0], maps, titles):
        xs, ys, Z = m
        Zm = np.ma.masked_invalid(np.array(Z, dtype=float))
        mesh = ax.pcolormesh(edges(xs), edges(ys), Zm, vmin=vmin, vmax=vmax,
                             cmap="viridis", shading="flat")
        fig.colorbar(mesh, ax=ax)
        init = [r for r in history if r[0] == 0]
        infill = [r for r in history if r[0] > 0]
        ax.scatter([r[1] for r in init], [r[2] for r in init], marker="s",
                   facecolors="none", edgecolors="white", label="initial design")
        ax.scatter([r[1] for r in infill], [r[2] for r in infill], s=14, c="red",
                   label="infill")
        for r in infill:
            ax.annotate(str(int(r[0])), (r[1], r[2]), fontsize=6, color="white",
                        xytext=(2, 2), textcoords="offset points")
        if path:
            ax.plot([p[0] for p in path], [p[1] for p in path], "-", color="orange",
                    lw=1.2, label="incumbent path")
            ax.scatter([path[-1][0]], [path[-1][1]], marker="*", s=180, c="gold",
                       edgecolors="black", zorder=5,
                       label=f"optimum {path[-1][2]:.2f} $/MWh")
        if not dense and others and ax is axes[0][0]:
            ax.scatter([p[0] for p in others], [p[1] for p in others], s=4,
                       c="grey", label="other stored plants")
        ax.set_xlabel("column spacing c_s [m]")
        ax.set_ylabel("column diameter c_d [m]")
        ax.set_title(title + what)
    axes[0][0].legend(fontsize=7, loc="upper right")
    fig.tight_layout()
    final = os.path.join(dir_, png)
    tmp = final + ".tmp"
    fig.savefig(tmp, dpi=110, format="png")
    os.replace(tmp, final)
    plt.close(fig)
    print(final)


if __name__ == "__main__":
    try:
        main(sys.argv)
    except InputError as e:
        print(f"plot_optimize: {e}", file=sys.stderr)
        sys.exit(1)
