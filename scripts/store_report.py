#!/usr/bin/env python3
"""Per-case tables of a results store (docs/store-format.md), as markdown.

Usage: python3 scripts/store_report.py DIR/results.sqlite [--theta-max-deg=T]

1. Where the time goes: per wind case, the verdicts and the mean and total
   solve time by status (sum of solve_time_s over every process).
2. Trust: per wind case, the replay verdicts of the optimal solves on the
   nonlinear ROM, the largest |replayed - optimal| / optimal power, and the
   solves whose optimum is above the rotor's power ceiling.
Reads the store only (read-only URI); prints to stdout.
"""
import argparse
import sqlite3
import sys


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("store")
    ap.add_argument("--theta-max-deg", type=float, default=None)
    a = ap.parse_args()
    try:
        db = sqlite3.connect(f"file:{a.store}?mode=ro", uri=True)
    except sqlite3.Error as e:
        sys.exit(f"{a.store}: {e}")
    where, args = "", ()
    if a.theta_max_deg is not None:
        where, args = "WHERE p.theta_max_deg = ?", (a.theta_max_deg,)
    rows = db.execute(
        "SELECT s.wind_case, s.wind_mean_mps, s.status, COUNT(*), AVG(s.solve_time_s), "
        "SUM(s.solve_time_s) FROM solves s JOIN plants p ON p.id = s.plant_id "
        f"{where} GROUP BY s.wind_case, s.status ORDER BY s.wind_case, s.status", args).fetchall()
    print("| case | mean wind | verdicts | mean solve | total |")
    print("|---|---|---|---|---|")
    cases = {}
    for case, wind, status, n, mean, total in rows:
        cases.setdefault((case, wind), []).append((status, n, mean or 0, total or 0))
    for (case, wind), st in cases.items():
        verdicts = ", ".join(f"{s} {n}" for s, n, _, _ in st)
        means = " / ".join(f"{m:.2f} s" for _, _, m, _ in st)
        total = sum(t for _, _, _, t in st)
        print(f"| {case} | {wind:g} m/s | {verdicts} | {means} | {total:.0f} s |")
    print()
    rows = db.execute(
        "SELECT s.wind_case, s.replay_verdict, COUNT(*), "
        "MAX(ABS(s.replay_avg_power_W - s.avg_power_W) / ABS(s.avg_power_W)), "
        "SUM(s.avg_power_W > s.power_ceiling_W) FROM solves s JOIN plants p ON p.id = s.plant_id "
        f"{where}{' AND' if where else 'WHERE'} s.status = 'optimal' "
        "GROUP BY s.wind_case, s.replay_verdict ORDER BY s.wind_case, s.replay_verdict",
        args).fetchall()
    print("| case | replay verdicts of the optimal solves | largest power error | above the ceiling |")
    print("|---|---|---|---|")
    trust = {}
    for case, verdict, n, err, above in rows:
        trust.setdefault(case, []).append((verdict, n, err, above))
    for case, vs in trust.items():
        verdicts = ", ".join(f"{v} {n}" for v, n, _, _ in vs)
        errs = [e for _, _, e, _ in vs if e is not None]
        err = f"{100 * max(errs):.1f} %" if errs else "-"
        print(f"| {case} | {verdicts} | {err} | {sum(x or 0 for _, _, _, x in vs)} |")


if __name__ == "__main__":
    main()
