#!/usr/bin/python3
"""Maps of a plant sweep: LCOE, AEP and capital cost over (c_s, c_d).

    scripts/plot_sweep.py lcoe.csv --out DIR [--theta 6]

Reads the sweep's lcoe.csv, whose header is exactly

    cs_m,cd_m,theta_max_deg,feasible,aep_MWh,capex_per_kW,lcoe_per_MWh,n_infeasible_cases

(one row per design and pitch limit; feasible is 1/0 for the static
stability of the design; an infeasible design has an empty, inf or nan LCOE
and AEP; LCOE is +inf for a design none of whose wind cases is feasible).
For every pitch limit in the file (or only --theta) it writes

    DIR/lcoe_theta<T>.png  DIR/aep_theta<T>.png  DIR/capex_theta<T>.png

with T the limit in degrees without trailing zeros (6, 5.5). Each map is a
pcolormesh over c_s (x) and c_d (y): one cell per design, centred on it,
cell edges half-way between neighbouring grid values, so every colour is a
computed value (no interpolation). Cells without a finite value are blank.
Marks: a star at the grid optimum (the feasible design of least finite
LCOE; the first in file order on a tie), annotated with the map's value
there and its coordinates; a grey x on each statically infeasible design;
a small black dot with the count on each design some of whose wind cases
were infeasible. On a dense grid (more than 15 values on an axis) the ticks
are numeric, the statically infeasible designs are grey cells and red
contours labelled "n|n+1" separate regions of different numbers of
infeasible wind cases. The LCOE colour scale ends at the 90th percentile
of the map's values and the AEP scale starts at the 10th (a case that turns
infeasible makes both jump); the designs beyond saturate, shown by an arrow
on the colorbar.
Grid points absent from the file (a sweep that has not
finished) are left blank and counted in the subtitle; the axes are the
distinct c_s and c_d values present.

Prints per pitch limit one line
    theta 6: optimum 86.27 $/MWh at cs 36.0 m, cd 20.9 m
(or "theta 6: no design with a finite LCOE"), then the files written.

Bad input (missing file, wrong header, a malformed value, a duplicated
design, an unknown --theta) gives a one-line error naming file:line or the
argument and exit code 1. PNGs are rendered to temporary names in DIR and
renamed only once all of them are complete, so an error leaves none.

Needs python3-matplotlib and python3-numpy (Debian): hence Debian's
/usr/bin/python3 in the first line, where apt installs them.
"""
import argparse
import csv
import math
import os
import sys

HEADER = ["cs_m", "cd_m", "theta_max_deg", "feasible", "aep_MWh",
          "capex_per_kW", "lcoe_per_MWh", "n_infeasible_cases"]


class InputError(Exception):
    """One-line message for the user; exit code 1."""


def fail(message):
    print(f"plot_sweep: {message}", file=sys.stderr)
    sys.exit(1)


def format_theta(theta):
    """6.0 -> '6', 5.5 -> '5.5' (the pitch limit in file names and text)."""
    text = f"{theta:.6f}".rstrip("0").rstrip(".")
    return "0" if text in ("", "-0") else text


def format_coord(value):
    """Coordinates with one decimal, or more when the grid value needs it."""
    for digits in (1, 2, 3):
        if abs(round(value, digits) - value) < 1e-9:
            return f"{value:.{digits}f}"
    return f"{value:.4f}"


def parse_float(text, where, column, allow_missing):
    """A finite float, or (allow_missing) nan for empty and +-inf/nan."""
    stripped = text.strip()
    if stripped == "":
        if allow_missing:
            return math.nan
        raise InputError(f"{where}: {column} is empty; expected a number")
    try:
        value = float(stripped)
    except ValueError:
        raise InputError(f"{where}: {column} is '{stripped}'; expected a number")
    if not math.isfinite(value) and not allow_missing:
        raise InputError(f"{where}: {column} is '{stripped}'; expected a finite number")
    return value


def read_sweep(path):
    """Rows of lcoe.csv as dicts; raises InputError naming path:line."""
    try:
        handle = open(path, newline="", encoding="utf-8")
    except OSError as error:
        raise InputError(f"{path}: cannot open ({error.strerror})")
    rows = []
    seen = {}
    with handle:
        reader = csv.reader(handle)
        try:
            header = next(reader, None)
            if header is None:
                raise InputError(f"{path}:1: empty file; expected the header "
                                 f"'{','.join(HEADER)}'")
            if [h.strip() for h in header] != HEADER:
                raise InputError(f"{path}:1: header is '{','.join(header)}'; "
                                 f"expected exactly '{','.join(HEADER)}'")
            for fields in reader:
                where = f"{path}:{reader.line_num}"
                if not fields or all(f.strip() == "" for f in fields):
                    continue  # blank line
                if len(fields) != len(HEADER):
                    raise InputError(f"{where}: {len(fields)} fields; expected "
                                     f"{len(HEADER)}")
                row = {"line": reader.line_num}
                for column in ("cs_m", "cd_m", "theta_max_deg"):
                    row[column] = parse_float(fields[HEADER.index(column)],
                                              where, column, False)
                feasible = fields[3].strip()
                if feasible not in ("0", "1"):
                    raise InputError(f"{where}: feasible is '{feasible}'; "
                                     "expected 1 or 0")
                row["feasible"] = feasible == "1"
                for column in ("aep_MWh", "capex_per_kW", "lcoe_per_MWh"):
                    row[column] = parse_float(fields[HEADER.index(column)],
                                              where, column, True)
                count = fields[7].strip()
                if count == "":
                    row["n_infeasible_cases"] = 0
                elif count.isdigit():
                    row["n_infeasible_cases"] = int(count)
                else:
                    raise InputError(f"{where}: n_infeasible_cases is '{count}'; "
                                     "expected a count (integer >= 0) or empty")
                if not row["feasible"] and (math.isfinite(row["lcoe_per_MWh"]) or
                                            math.isfinite(row["aep_MWh"])):
                    raise InputError(f"{where}: an infeasible design (feasible 0) "
                                     "has a finite LCOE or AEP; expected empty, "
                                     "inf or nan")
                key = (row["cs_m"], row["cd_m"], row["theta_max_deg"])
                if key in seen:
                    raise InputError(f"{where}: design cs {key[0]:g} m, cd "
                                     f"{key[1]:g} m, theta {key[2]:g} already on "
                                     f"line {seen[key]}")
                seen[key] = reader.line_num
                rows.append(row)
        except csv.Error as error:
            raise InputError(f"{path}:{reader.line_num}: {error}")
        except UnicodeDecodeError:
            raise InputError(f"{path}: not UTF-8 text")
    if not rows:
        raise InputError(f"{path}: no data rows after the header")
    return rows


def cell_edges(values):
    """Edges of cells centred on sorted distinct values (half-way between)."""
    if len(values) == 1:
        half = max(abs(values[0]) * 0.02, 0.5)
        return [values[0] - half, values[0] + half]
    mids = [(a + b) / 2 for a, b in zip(values[:-1], values[1:])]
    return ([values[0] - (mids[0] - values[0])] + mids +
            [values[-1] + (values[-1] - mids[-1])])


MAPS = (
    # file stem, column, scale, colorbar label, value format
    ("lcoe", "lcoe_per_MWh", 1.0, "LCOE [\\$/MWh]", "{:.2f} \\$/MWh"),
    ("aep", "aep_MWh", 1e-3, "AEP [GWh/yr]", "{:.2f} GWh/yr"),
    ("capex", "capex_per_kW", 1.0, "capital cost [\\$/kW]", "{:.0f} \\$/kW"),
)
TITLES = {"lcoe": "LCOE", "aep": "AEP", "capex": "Capital cost"}


def optimum_of(rows):
    best = None
    for row in rows:
        if row["feasible"] and math.isfinite(row["lcoe_per_MWh"]):
            if best is None or row["lcoe_per_MWh"] < best["lcoe_per_MWh"]:
                best = row
    return best

# Above this many values on an axis a map is dense: numeric ticks, the
# statically infeasible designs as grey cells and the infeasible wind cases
# as contours of their count instead of one mark and label per design.
DENSE = 15


def mark_sparse(ax, rows, xs, infeasible, with_cases):
    """An x on each infeasible design, a dot and the count on each design
    with infeasible wind cases."""
    if infeasible:
        ax.scatter([r["cs_m"] for r in infeasible], [r["cd_m"] for r in infeasible],
                   marker="x", s=70, color="0.45", linewidths=2,
                   label="statically infeasible design", zorder=3)
    if with_cases:
        ax.scatter([r["cs_m"] for r in with_cases], [r["cd_m"] for r in with_cases],
                   marker="o", s=12, color="black", zorder=3,
                   label="n of its wind cases infeasible")
        dx = (cell_edges(xs)[-1] - cell_edges(xs)[0]) * 0.012
        for r in with_cases:
            ax.annotate(str(r["n_infeasible_cases"]), (r["cs_m"], r["cd_m"]),
                        xytext=(r["cs_m"] + dx, r["cd_m"]), fontsize=8,
                        va="center", ha="left", zorder=3,
                        bbox=dict(boxstyle="round,pad=0.1", fc="white",
                                  ec="none", alpha=0.7))


def mark_dense(plt, np, ax, rows, xs, ys, infeasible):
    """Grey cells for the infeasible designs; red contours, labelled with
    the count, between regions of different numbers of infeasible wind
    cases."""
    if infeasible:
        grey = np.full((len(ys), len(xs)), np.nan)
        for r in infeasible:
            grey[ys.index(r["cd_m"]), xs.index(r["cs_m"])] = 1.0
        ax.pcolormesh(cell_edges(xs), cell_edges(ys), np.ma.masked_invalid(grey),
                      cmap=plt.matplotlib.colors.ListedColormap(["0.6"]),
                      shading="flat", zorder=2)
        ax.fill_between([], [], color="0.6", label="statically infeasible design")
    counts = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        if r["feasible"]:
            counts[ys.index(r["cd_m"]), xs.index(r["cs_m"])] = r["n_infeasible_cases"]
    present = sorted({int(c) for c in counts[np.isfinite(counts)]})
    if len(present) > 1:
        levels = [c + 0.5 for c in present[:-1]]
        lines = ax.contour(xs, ys, np.ma.masked_invalid(counts), levels=levels,
                           colors="red", linewidths=1.0, zorder=3)
        ax.clabel(lines, fmt=lambda v: f"{round(v - 0.5)}|{round(v + 0.5)}",
                  fontsize=7, inline=True)
        ax.plot([], [], color="red", lw=1.0,
                label="n | n+1 infeasible wind cases")


def colour_limits(np, values, column):
    """(vmin, vmax, colorbar extend) of a map's finite values. LCOE and AEP
    jump where a wind case turns infeasible (its energy counts as zero),
    which would squeeze the rest of the map into one colour: the LCOE scale
    ends at the 90th percentile and the AEP scale starts at the 10th, and
    the designs beyond saturate (an arrow on the colorbar). Capital cost is
    never clipped."""
    finite = values.compressed()
    if column == "capex_per_kW" or finite.size < 10:
        return None, None, "neither"
    lo, hi = float(finite.min()), float(finite.max())
    if column == "lcoe_per_MWh":
        cut = float(np.percentile(finite, 90))
        return (lo, cut, "max") if lo < cut < hi else (None, None, "neither")
    cut = float(np.percentile(finite, 10))
    return (cut, hi, "min") if lo < cut < hi else (None, None, "neither")


def render(plt, np, rows, theta, stem, column, scale, label, value_format,
           best, target):
    xs = sorted({r["cs_m"] for r in rows})
    ys = sorted({r["cd_m"] for r in rows})
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        grid[ys.index(r["cd_m"]), xs.index(r["cs_m"])] = r[column] * scale
    missing = len(xs) * len(ys) - len(rows)
    values = np.ma.masked_invalid(grid)

    fig, ax = plt.subplots(figsize=(7.0, 5.6), dpi=120)
    if values.count() > 0:
        vmin, vmax, extend = colour_limits(np, values, column)
        mesh = ax.pcolormesh(cell_edges(xs), cell_edges(ys), values,
                             cmap="viridis", shading="flat", vmin=vmin, vmax=vmax)
        fig.colorbar(mesh, ax=ax, label=label, extend=extend)
    ax.set_xlim(cell_edges(xs)[0], cell_edges(xs)[-1])
    ax.set_ylim(cell_edges(ys)[0], cell_edges(ys)[-1])
    dense = max(len(xs), len(ys)) > DENSE
    if not dense:
        ax.set_xticks(xs)
        ax.set_yticks(ys)
        ax.set_xticklabels([format_coord(x) for x in xs],
                           rotation=45 if len(xs) > 8 else 0)
        ax.set_yticklabels([format_coord(y) for y in ys])
    ax.set_xlabel("column spacing $c_s$ [m]")
    ax.set_ylabel("column diameter $c_d$ [m]")

    infeasible = [r for r in rows if not r["feasible"]]
    with_cases = [r for r in rows if r["feasible"] and r["n_infeasible_cases"] > 0]
    if dense:
        mark_dense(plt, np, ax, rows, xs, ys, infeasible)
    else:
        mark_sparse(ax, rows, xs, infeasible, with_cases)
    if best is not None:
        ax.scatter([best["cs_m"]], [best["cd_m"]], marker="*", s=320,
                   color="gold", edgecolors="black", linewidths=1.0, zorder=4,
                   label="grid optimum (least LCOE)")
        value = best[column] * scale
        value_text = value_format.format(value) if math.isfinite(value) else "n/a"
        prefix = "" if stem == "lcoe" else "at the LCOE optimum: "
        text = (f"{prefix}{value_text}\n$c_s$ {format_coord(best['cs_m'])} m, "
                f"$c_d$ {format_coord(best['cd_m'])} m")
        # Point the label towards the middle of the map so it stays inside.
        x_mid = (xs[0] + xs[-1]) / 2
        y_mid = (ys[0] + ys[-1]) / 2
        ax.annotate(text, (best["cs_m"], best["cd_m"]),
                    xytext=(-18 if best["cs_m"] > x_mid else 18,
                            -30 if best["cd_m"] > y_mid else 30),
                    textcoords="offset points", fontsize=9, zorder=5,
                    ha="right" if best["cs_m"] > x_mid else "left",
                    va="top" if best["cd_m"] > y_mid else "bottom",
                    bbox=dict(boxstyle="round,pad=0.3", fc="white", ec="0.3",
                              alpha=0.9),
                    arrowprops=dict(arrowstyle="-", color="black", lw=0.8))

    n_infeasible = len(infeasible)
    subtitle = (f"{len(rows)} designs, {n_infeasible} statically infeasible, "
                f"{len(with_cases)} with infeasible wind cases")
    if missing:
        subtitle += (f", {missing} grid point{'s' if missing > 1 else ''} "
                     "missing (blank)")
    if best is None:
        subtitle += "; no finite LCOE"
    ax.set_title(f"{TITLES[stem]}, pitch limit $\\theta_{{max}}$ = "
                 f"{format_theta(theta)}°\n{subtitle}", fontsize=10)
    handles, _ = ax.get_legend_handles_labels()
    if handles:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13 if not dense else -0.1),
                  ncol=3 if not dense else 2,
                  fontsize=8, frameon=False, scatterpoints=1)
    fig.tight_layout()
    fig.savefig(target, format="png")
    plt.close(fig)


def main(argv):
    parser = argparse.ArgumentParser(
        description="LCOE, AEP and capital-cost maps of a sweep's lcoe.csv.")
    parser.error = lambda message: fail(message)  # one line, exit 1
    parser.add_argument("csv", help="the sweep's lcoe.csv")
    parser.add_argument("--out", required=True, help="folder for the PNGs")
    parser.add_argument("--theta", help="only this pitch limit [deg]")
    args = parser.parse_args(argv)

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import numpy as np
    except ImportError as error:
        fail(f"{sys.executable} cannot import {error.name}; install the Debian "
             "packages python3-matplotlib and python3-numpy "
             "(scripts/install-deps.sh) and run with /usr/bin/python3")

    try:
        rows = read_sweep(args.csv)
        thetas = sorted({r["theta_max_deg"] for r in rows})
        if args.theta is not None:
            try:
                wanted = float(args.theta)
            except ValueError:
                raise InputError(f"--theta '{args.theta}': expected a number [deg]")
            match = [t for t in thetas if abs(t - wanted) < 1e-9]
            if not match:
                raise InputError(f"--theta {args.theta}: no rows with that "
                                 f"theta_max_deg in {args.csv} (present: "
                                 f"{', '.join(format_theta(t) for t in thetas)})")
            thetas = match
        names = [format_theta(t) for t in thetas]
        if len(set(names)) != len(names):
            raise InputError(f"{args.csv}: pitch limits {', '.join(map(str, thetas))} "
                             "differ below 1e-6 deg and would share file names")
        if os.path.exists(args.out) and not os.path.isdir(args.out):
            raise InputError(f"--out {args.out}: exists and is not a folder")
        try:
            os.makedirs(args.out, exist_ok=True)
        except OSError as error:
            raise InputError(f"--out {args.out}: cannot create ({error.strerror})")
    except InputError as error:
        fail(str(error))

    pending = []  # (temporary, final)
    lines = []
    try:
        for theta, name in zip(thetas, names):
            subset = [r for r in rows if r["theta_max_deg"] == theta]
            best = optimum_of(subset)
            if best is None:
                lines.append(f"theta {name}: no design with a finite LCOE")
            else:
                lines.append(f"theta {name}: optimum {best['lcoe_per_MWh']:.2f} $/MWh "
                             f"at cs {format_coord(best['cs_m'])} m, "
                             f"cd {format_coord(best['cd_m'])} m")
            for stem, column, scale, label, value_format in MAPS:
                final = os.path.join(args.out, f"{stem}_theta{name}.png")
                temporary = os.path.join(
                    args.out, f".{stem}_theta{name}.png.tmp{os.getpid()}")
                pending.append((temporary, final))
                render(plt, np, subset, theta, stem, column, scale, label,
                       value_format, best, temporary)
        for temporary, final in pending:
            os.replace(temporary, final)
    except BaseException as error:
        for temporary, _ in pending:
            try:
                os.remove(temporary)
            except OSError:
                pass
        if isinstance(error, OSError):
            fail(f"--out {args.out}: cannot write ({error.strerror or error})")
        raise
    for line in lines:
        print(line)
    for _, final in pending:
        print(f"wrote {final}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
