"""The default orientation level E = 1 from Python (derivations/galerkin.md §17).

roughgas.hcs(theory="galerkin") and roughgas.sweep(theory="galerkin") without
galerkin_orientation solve the E = 1 ladder (20, 5, 1) against (16, 4, 1), as the CLI's default
and its --galerkin-orientation 1; galerkin_orientation=0 keeps the isotropic level.
"""

import unittest

import roughgas

from test_roughgas import cli_json

RUNAWAY = {"size_ratio": 1.5, "mass_ratio": 3.375}


class GalerkinDefaultLevelTest(unittest.TestCase):
    def test_hcs_default_is_level_one(self):
        got = roughgas.hcs(theory="galerkin", **RUNAWAY)
        want = cli_json("hcs", "--theory", "galerkin", "--json", "--size-ratio", "1.5",
                        "--mass-ratio", "3.375", "--galerkin-orientation", "1")
        self.assertEqual(got, want)
        rungs = got["convergence"]["rungs"]
        self.assertEqual([(r["spin_nodes"], r["laguerre"], r["orientation"]) for r in rungs],
                         [(16, 4, 1), (20, 5, 1)])
        # at the runaway E = 0 is ~15 % off in T1rot/T2rot (galerkin.md §10-11): a default still
        # at E = 0 fails here (a 2 % threshold)
        e0 = roughgas.hcs(theory="galerkin", galerkin_orientation=0, **RUNAWAY)
        self.assertNotIn("orientation", e0["convergence"]["rungs"][1])
        ratio = got["impurity"]["tau_rot"] / e0["impurity"]["tau_rot"]
        self.assertGreater(abs(ratio - 1.0), 0.02)

    def test_sweep_default_row_equals_hcs(self):
        # the sweep's host ladder is hcs()'s host ladder: the same numbers at the default level
        got = roughgas.sweep(theory="galerkin", vary="size_ratio", start=1.5, stop=1.5, points=1,
                             mass_law="equal_density")
        d = roughgas.hcs(theory="galerkin", size_ratio=float(got["size_ratio"][0]),
                         mass_ratio=float(got["mass_ratio"][0]), galerkin_orientation=1)
        self.assertEqual(got["tau_rot"][0], d["impurity"]["tau_rot"])
        self.assertEqual(got["tau_tr"][0], d["impurity"]["tau_tr"])
        self.assertEqual(got["galerkin_status"][0], d["convergence"]["certificate"]["status"])


if __name__ == "__main__":
    unittest.main()
