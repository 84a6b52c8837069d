"""Tests of the fowtccd Python module against the fowtccd CLI (run by CTest:
PYTHONPATH holds the module's build folder, FOWTCCD_CLI the CLI binary)."""
import csv
import json
import math
import os
import shutil
import sqlite3
import subprocess
import tempfile
import unittest

# fowtccd before numpy: the CLI's LAPACK calls its BLAS through the first
# library of the link that has it (docs/python.md, "Identical to the CLI");
# numpy loaded first would bind it to numpy's BLAS and move the last bits.
import fowtccd  # noqa: I001

import numpy as np

CLI = os.environ.get("FOWTCCD_CLI", "fowtccd")

# The short study of the CLI tests (tests/test_util.cc ShortSweepConfig): a
# 60 s horizon on 241 nodes, as a variant of the default.
SHORT = {"wind_cases": {"horizon_s": 60.0}, "solver": {"nodes": 241}}


def run_cli(*args):
    r = subprocess.run([CLI, *args], capture_output=True, text=True)
    if r.returncode != 0:
        raise AssertionError(f"fowtccd {' '.join(args)}: exit {r.returncode}\n{r.stderr}")
    return r


def read_json(path):
    with open(path) as f:
        return json.load(f)


class Temp(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="fowtccd_py_")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def short_config_file(self):
        """SHORT as a study file the CLI reads: the variant the module writes."""
        p = self.path("short.json.yaml")
        with open(p, "w") as f:
            json.dump({"schema_version": 1, "base": fowtccd.default_config_path(), **SHORT}, f)
        return p


class EvaluateTest(Temp):
    def test_lcoe_equals_the_cli(self):
        run_cli("evaluate", "--cs=51.75", "--cd=12.5", "--threads=2", "--out=" + self.path("cli"))
        cli = read_json(self.path("cli/summary.json"))
        r = fowtccd.evaluate(51.75, 12.5, threads=2)
        self.assertTrue(r["feasible"])
        self.assertTrue(math.isclose(r["lcoe_per_MWh"], cli["lcoe_per_MWh"], rel_tol=1e-9),
                        (r["lcoe_per_MWh"], cli["lcoe_per_MWh"]))
        for key in ("aep_MWh", "capex_per_kW", "opex_per_kW_yr"):
            self.assertTrue(math.isclose(r[key], cli[key], rel_tol=1e-9), key)
        for key in ("cs_m", "cd_m", "feasible", "reason", "n_infeasible_cases",
                    "n_replays_not_consistent", "n_cases_above_ceiling"):
            self.assertEqual(r[key], cli[key], key)
        with open(self.path("cli/cases.csv")) as f:
            rows = list(csv.DictReader(f))
        cases = r["cases"]
        self.assertEqual(len(cases["case"]), len(rows))
        for k, row in enumerate(rows):
            self.assertEqual(cases["case"][k], int(row["case"]))
            self.assertEqual(cases["status"][k], row["status"])
            self.assertEqual(cases["replay_verdict"][k], row["replay_verdict"])
            if row["avg_power_W"]:
                self.assertTrue(math.isclose(cases["avg_power_W"][k], float(row["avg_power_W"]),
                                             rel_tol=1e-9))
            else:
                self.assertTrue(np.isnan(cases["avg_power_W"][k]))

    def test_bad_arguments_raise_value_error_naming_them(self):
        for kwargs, text in [
            (dict(cs=1000, cd=12.5), "c_s=1000"),  # outside the cost model's box
            (dict(cs=51.75, cd=12.5, theta_max_deg=-1), "theta_max_deg: expected a bound"),
            (dict(cs=-1, cd=12.5), "cs: expected a positive length"),
            (dict(cs=51.75, cd=12.5, omega_max_radps=0), "omega_max_radps"),
            (dict(cs=51.75, cd=12.5, threads=-1), "threads"),
            (dict(cs=51.75, cd=12.5, plant_model="x"), "plant_model"),
            (dict(cs=51.75, cd=12.5, config=self.path("missing.yaml")), "missing.yaml"),
            (dict(cs=51.75, cd=12.5, config={"solver": {"nodes": 1}}),
             "the config dict:"),
            (dict(cs=51.75, cd=12.5, config={"no_such_key": 1}), "no_such_key"),
        ]:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(ValueError) as c:
                    fowtccd.evaluate(**kwargs)
                self.assertIn(text, str(c.exception))
                self.assertNotIn("\n", str(c.exception))

    def test_a_dict_config_is_a_variant_of_the_default(self):
        # An unstable design is a result, not an error.
        r = fowtccd.evaluate(36, 6, config=SHORT)
        self.assertFalse(r["feasible"])
        self.assertNotEqual(r["reason"], "")
        self.assertIsNone(r["lcoe_per_MWh"])
        self.assertEqual(len(r["cases"]["case"]), 0)
        # None removes the default's key: the steel-mass cost model's corner
        # values at its corners.
        steel = {**SHORT, "cost": {"capital_model": "steel_mass", "capital_table": None,
                                   "capital_at_min_plant_per_kw": 4740.7,
                                   "capital_at_max_plant_per_kw": 5407.2}}
        self.assertAlmostEqual(fowtccd.evaluate(36, 6, config=steel)["capex_per_kW"], 4740.7)
        self.assertAlmostEqual(fowtccd.evaluate(78, 24, config=steel)["capex_per_kW"], 5407.2)


class SolveTest(Temp):
    def test_case_equals_the_cli(self):
        cfg = self.short_config_file()
        run_cli("solve", "--config=" + cfg, "--case=6", "--out=" + self.path("cli"))
        cli = read_json(self.path("cli/summary.json"))
        r = fowtccd.solve(case=6, config=SHORT)
        for key in ("status", "iterations", "nodes", "active_constraints", "wind"):
            self.assertEqual(r[key], cli[key], key)
        for key in ("avg_power_W", "objective", "power_ceiling_W", "horizon_s"):
            self.assertTrue(math.isclose(r[key], cli[key], rel_tol=1e-9), key)
        self.assertEqual(r["replay"]["verdict"], cli["replay"]["verdict"])
        with open(self.path("cli/trajectory.csv")) as f:
            rows = list(csv.DictReader(f))
        traj = r["trajectory"]
        self.assertEqual(list(traj.keys()), list(rows[0].keys()))
        self.assertEqual(len(traj["t_s"]), 241)
        np.testing.assert_allclose(traj["gen_torque_Nm"],
                                   [float(x["gen_torque_Nm"]) for x in rows], rtol=1e-9)
        self.assertIsNotNone(r["replay_trajectory"])

    def test_wind_array(self):
        w = 12 + np.sin(np.linspace(0, 6, 601))
        r = fowtccd.solve(wind=w, dt=0.1, nodes=201)
        self.assertEqual(r["status"], "optimal")
        self.assertEqual(r["wind"], "array")
        self.assertAlmostEqual(r["horizon_s"], 60.0)
        t = np.column_stack([np.arange(601) * 0.1, w])
        r2 = fowtccd.solve(wind=t, nodes=201)
        self.assertEqual(r2["avg_power_W"], r["avg_power_W"])

    def test_bad_arguments_raise(self):
        w = np.full(11, 10.0)
        for kwargs, text in [
            (dict(), "case=N or wind=ARRAY is required"),
            (dict(case=1, wind=w, dt=1), "exclude each other"),
            (dict(case=99), "case: expected a wind case 1..11"),
            (dict(wind=w), "dt:"),
            (dict(case=1, theta_max_deg=46), "theta_max_deg"),
            (dict(case=1, cs=50), "cs and cd go together"),
            (dict(case=1, solver="x"), "solver"),
            (dict(case=1, nodes=2), "nodes"),
            (dict(case=1, source="bogus"), "source"),
            (dict(case=1, output_constraints=["x"]), "output_constraints"),
        ]:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(ValueError) as c:
                    fowtccd.solve(**kwargs)
                self.assertIn(text, str(c.exception))


class OuterLoopTest(Temp):
    def test_optimize_matches_the_cli_history(self):
        cfg = self.short_config_file()
        common = ["--initial=2x2", "--budget=6", "--threads=2"]
        run_cli("optimize", "--config=" + cfg, "--out=" + self.path("cli"), *common)
        r = fowtccd.optimize(self.path("py"), initial=(2, 2), budget=6, threads=2,
                             config=SHORT, quiet=True)
        with open(self.path("cli/history.csv")) as f:
            cli_history = f.read()
        with open(self.path("py/history.csv")) as f:
            self.assertEqual(f.read(), cli_history)
        cli = read_json(self.path("cli/summary.json"))
        self.assertEqual(r["settings_hash"], cli["settings_hash"])
        self.assertEqual(r["lcoe_per_MWh"], cli["lcoe_per_MWh"])
        self.assertEqual(r["plant_evaluations"], len(r["history"]["iteration"]))
        self.assertEqual(np.nanmin(r["history"]["lcoe_per_MWh"]), r["lcoe_per_MWh"])

    def test_sweep_matches_the_cli_and_its_store_reads_with_sqlite3(self):
        cfg = self.short_config_file()
        run_cli("sweep", "--config=" + cfg, "--grid=2x2", "--theta-max-deg=6,8", "--threads=2",
                "--out=" + self.path("cli"))
        r = fowtccd.sweep(self.path("py"), grid=(2, 2), theta_max_deg=[6, 8], threads=2,
                          config=SHORT, quiet=True)
        with open(self.path("cli/lcoe.csv")) as a, open(self.path("py/lcoe.csv")) as b:
            self.assertEqual(b.read(), a.read())
        self.assertEqual(r["plants"], 8)
        self.assertEqual(r["evaluated"], 8)
        self.assertEqual(len(r["lcoe"]["cs_m"]), 8)
        with sqlite3.connect(r["store"]) as db:
            (n,) = db.execute("SELECT count(*) FROM plants").fetchone()
        self.assertEqual(n, 8)
        again = fowtccd.sweep(self.path("py"), grid=(2, 2), theta_max_deg=[6, 8], threads=2,
                              config=SHORT, quiet=True)
        self.assertEqual(again["reused"], 8)
        self.assertEqual(again["solves"], 0)

    def test_bad_arguments_raise(self):
        for f, kwargs, text in [
            (fowtccd.optimize, dict(budget=0), "budget: expected 1..2000"),
            (fowtccd.optimize, dict(budget="x"), "budget: expected an integer"),
            (fowtccd.optimize, dict(theta_max_deg=-1), "theta_max_deg: expected a bound"),
            (fowtccd.sweep, dict(grid=(0, 3)), "grid: expected NSxND"),
            (fowtccd.sweep, dict(theta_max_deg=[6, 6]), "theta_max_deg: bound 6 given twice"),
        ]:
            with self.subTest(kwargs=kwargs):
                with self.assertRaises(ValueError) as c:
                    f(self.path("bad"), config=SHORT, quiet=True, **kwargs)
                self.assertIn(text, str(c.exception))


if __name__ == "__main__":
    unittest.main()
