"""CTest driver for scripts/plot_sweep.py (standard library only).

    plot_sweep_test.py PYTHON SCRIPT WORK_DIR

Writes a synthetic lcoe.csv (a 6 x 5 plant grid at two pitch limits, with
statically infeasible designs, designs with infeasible wind cases, an
all-cases-infeasible design (LCOE inf) and a nan, and a known optimum),
runs the script and checks: every expected PNG exists, is a PNG (signature
and IHDR chunk) of nonzero size; the printed optimum of each pitch limit is
the least finite LCOE of the feasible designs, computed here independently;
--theta writes that limit only; a grid with a missing point still plots.
Bad input (wrong header, a non-numeric value, a missing file, an unknown
--theta) must exit 1 with one stderr line naming file:line or the argument,
and leave no PNG and no temporary file.
"""
import math
import os
import re
import shutil
import struct
import subprocess
import sys

HEADER = ("cs_m,cd_m,theta_max_deg,feasible,aep_MWh,capex_per_kW,"
          "lcoe_per_MWh,n_infeasible_cases")
CS = [30.0, 33.0, 36.0, 39.0, 42.0, 45.0]
CD = [18.0, 19.45, 20.9, 22.35, 23.8]
# (theta, optimum cs, optimum cd, optimum LCOE) by construction.
OPTIMA = {6.0: (36.0, 20.9, 86.27), 5.5: (39.0, 19.45, 88.1)}
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print(f"FAIL: {message}")


def synthetic_rows():
    """Rows (cs, cd, theta, feasible, aep, capex, lcoe, n_cases) as text."""
    rows = []
    for theta, (cs0, cd0, lcoe0) in OPTIMA.items():
        for cs in CS:
            for cd in CD:
                lcoe = lcoe0 + 0.02 * (cs - cs0) ** 2 + 0.9 * (cd - cd0) ** 2
                capex = 2800.0 + 6.0 * (cs - 30.0) + 25.0 * (cd - 18.0)
                aep = 1e5 * lcoe0 / lcoe * 0.66
                feasible, n_cases = 1, 0
                lcoe_text, aep_text = f"{lcoe:.6f}", f"{aep:.3f}"
                if cs == 30.0 and cd in (18.0, 19.45):
                    feasible, lcoe_text, aep_text = 0, "", ""  # statically unstable
                if cs == 33.0 and cd == 18.0:
                    feasible, lcoe_text, aep_text = 0, "nan", "nan"
                if cs == 45.0 and cd == 23.8:
                    n_cases, lcoe_text, aep_text = 11, "inf", "inf"  # no case feasible
                if cs == 42.0 and cd == 19.45:
                    n_cases = 2
                if cs == 36.0 and cd == 23.8:
                    n_cases = 1
                rows.append((cs, cd, theta, feasible, aep_text, f"{capex:.1f}",
                             lcoe_text, n_cases))
    return rows


def write_csv(path, rows, header=HEADER):
    with open(path, "w") as f:
        f.write(header + "\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")


def expected_optimum(rows, theta):
    """Least finite LCOE among feasible designs of one pitch limit."""
    best = None
    for cs, cd, t, feasible, _, _, lcoe, _ in rows:
        if t != theta or feasible != 1 or lcoe in ("", "nan", "inf"):
            continue
        if best is None or float(lcoe) < best[0]:
            best = (float(lcoe), cs, cd)
    return best


def coord(value):
    """A grid coordinate as the script prints it: one decimal unless more are needed."""
    return f"{value:.1f}" if round(value, 1) == value else f"{value:.2f}"


def is_png(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return False
    width, height = struct.unpack(">II", head[16:24])
    return width > 100 and height > 100


def run(python, script, *args):
    proc = subprocess.run([python, script, *args], capture_output=True, text=True)
    return proc.returncode, proc.stdout, proc.stderr


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def expect_error(python, script, work, name, args, pattern):
    out = os.path.join(work, f"out_{name}")
    code, stdout, stderr = run(python, script, *args, "--out", out)
    lines = stderr.strip().splitlines()
    check(code == 1, f"{name}: exit code {code}, expected 1 ({stderr.strip()})")
    check(len(lines) == 1, f"{name}: stderr has {len(lines)} lines, expected 1")
    check(re.search(pattern, stderr) is not None,
          f"{name}: stderr '{stderr.strip()}' does not match {pattern!r}")
    left = os.listdir(out) if os.path.isdir(out) else []
    check(not left, f"{name}: left files {left}")


def main():
    python, script, work = sys.argv[1:4]
    fresh(work)
    rows = synthetic_rows()
    csv_path = os.path.join(work, "lcoe.csv")
    write_csv(csv_path, rows)

    # All pitch limits.
    out = fresh(os.path.join(work, "out_all"))
    code, stdout, stderr = run(python, script, csv_path, "--out", out)
    check(code == 0, f"all: exit code {code}: {stderr.strip()}")
    for theta in OPTIMA:
        name = f"{theta:g}"
        for stem in ("lcoe", "aep", "capex"):
            png = os.path.join(out, f"{stem}_theta{name}.png")
            check(os.path.isfile(png) and os.path.getsize(png) > 0,
                  f"all: {png} missing or empty")
            if os.path.isfile(png):
                check(is_png(png), f"all: {png} is not a PNG")
        lcoe, cs, cd = expected_optimum(rows, theta)
        cs0, cd0, lcoe0 = OPTIMA[theta]
        check((lcoe, cs, cd) == (lcoe0, cs0, cd0),
              f"synthetic data: optimum {lcoe, cs, cd} is not the constructed one")
        line = f"theta {name}: optimum {lcoe:.2f} $/MWh at cs {coord(cs)} m, cd {coord(cd)} m"
        check(line in stdout.splitlines(), f"all: stdout lacks '{line}':\n{stdout}")
    check(sorted(os.listdir(out)) == sorted(
        f"{s}_theta{t:g}.png" for s in ("lcoe", "aep", "capex") for t in OPTIMA),
        f"all: unexpected files {sorted(os.listdir(out))}")
    check("theta 6: optimum 86.27 $/MWh at cs 36.0 m, cd 20.9 m" in stdout,
          "all: the 6 deg optimum line")

    # One pitch limit.
    out = fresh(os.path.join(work, "out_one"))
    code, stdout, stderr = run(python, script, csv_path, "--out", out, "--theta", "5.5")
    check(code == 0, f"one: exit code {code}: {stderr.strip()}")
    check(sorted(os.listdir(out)) == ["aep_theta5.5.png", "capex_theta5.5.png",
                                      "lcoe_theta5.5.png"],
          f"one: files {sorted(os.listdir(out))}")
    check("theta 5.5: optimum 88.10 $/MWh at cs 39.0 m, cd 19.4 m" not in stdout and
          "theta 5.5: optimum 88.10 $/MWh at cs 39.0 m, cd 19.45 m" in stdout,
          f"one: coordinates keep the grid's digits:\n{stdout}")

    # A sweep that has not finished: the optimum's own point is missing.
    partial = [r for r in rows if not (r[2] == 6.0 and r[0] == 36.0 and r[1] == 20.9)]
    partial_csv = os.path.join(work, "partial.csv")
    write_csv(partial_csv, partial)
    out = fresh(os.path.join(work, "out_partial"))
    code, stdout, stderr = run(python, script, partial_csv, "--out", out, "--theta", "6")
    check(code == 0, f"partial: exit code {code}: {stderr.strip()}")
    lcoe, cs, cd = expected_optimum(partial, 6.0)
    line = f"theta 6: optimum {lcoe:.2f} $/MWh at cs {coord(cs)} m, cd {coord(cd)} m"
    check(line in stdout.splitlines(), f"partial: stdout lacks '{line}':\n{stdout}")
    check(len(os.listdir(out)) == 3, f"partial: files {os.listdir(out)}")

    # Bad input.
    bad_header = os.path.join(work, "bad_header.csv")
    write_csv(bad_header, rows, header=HEADER.replace("lcoe_per_MWh", "lcoe"))
    expect_error(python, script, work, "header", [bad_header],
                 re.escape(bad_header) + r":1: header")
    bad_value = os.path.join(work, "bad_value.csv")
    broken = list(rows)
    broken[7] = (broken[7][0], "abc") + broken[7][2:]
    write_csv(bad_value, broken)
    expect_error(python, script, work, "value", [bad_value],
                 re.escape(bad_value) + r":9: cd_m is 'abc'")
    missing = os.path.join(work, "no_such.csv")
    expect_error(python, script, work, "missing", [missing],
                 re.escape(missing) + r": cannot open")
    expect_error(python, script, work, "theta", [csv_path, "--theta", "7"],
                 r"--theta 7: .*present: 5\.5, 6")

    if failures:
        print(f"{len(failures)} check(s) failed")
        return 1
    print("plot_sweep_test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
