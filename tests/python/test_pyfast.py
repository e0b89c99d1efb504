"""The speed paths of issue 23's targets change no result.

* `roughgas.hcs` with only number keywords (the physics and mixture flags, float or int
  values) builds its arguments without clap (src/python/conversions.rs `number_args`): the
  document equals the CLI's `hcs --json` with the same flags, and the one the clap route
  gives (numpy scalars and strings still go through clap), and bad values raise the same
  ValueError, naming the keyword and its range, as the clap route and the CLI;
* the equal-density sweep (the exact cube of each size ratio, decided without ryu when its
  decimal is short): columns, dtypes and shapes, equal to the CLI's CSV bit for bit.

Run by .ci/python with the other tests (ROUGHGAS_BIN names the CLI of the same tree).
"""

import unittest

import numpy as np

import roughgas
from test_roughgas import assert_column_equal, cli, cli_json, csv_table, keyword_spelling


def flags(kw):
    out = []
    for k, v in kw.items():
        out += [f"--{k.replace('_', '-')}", str(v)]
    return out


class HcsNumberKeywordsTest(unittest.TestCase):
    CASES = [
        {"size_ratio": 2.0, "mass_ratio": 8.0, "alpha": 0.8},
        {"alpha22": 0.7, "beta22": 0.3, "alpha12": 0.95, "beta12": -0.2, "kappa1": 0.1, "kappa2": 0.5},
        {"beta": -1.0},  # rotation decoupled
        {"mass_ratio": 3, "size_ratio": 1},  # ints: the flag's text, parsed as clap parses it
        {"kappa": 0.4, "beta": 0.1234567890123456789},
        {"concentration": 0.3, "alpha11": 0.7, "beta11": 0.2},
        {"alpha": 0.9, "size_ratio": None},  # None: left out
    ]

    def test_documents_equal_the_clis_and_the_clap_routes(self):
        for kw in self.CASES:
            with self.subTest(kw=kw):
                got = roughgas.hcs(**kw)
                given = {k: v for k, v in kw.items() if v is not None}
                self.assertEqual(got, cli_json("hcs", "--json", *flags(given)))
                # numpy scalars are not on the fast path: clap parses their text
                slow = {k: (np.float64(v) if v is not None else None) for k, v in kw.items()}
                self.assertEqual(got, roughgas.hcs(**slow))

    def test_bad_values_raise_what_the_clap_route_and_the_cli_raise(self):
        cases = [
            {"alpha12": 1.5},
            {"size_ratio": -1.0},
            {"mass_ratio": 0},
            {"kappa1": 5},
            {"beta22": float("nan")},
            {"alpha": float("inf")},
            {"concentration": 2.0},
            {"alpha11": 0.5},  # only with concentration
        ]
        for kw in cases:
            with self.subTest(kw=kw):
                with self.assertRaises(ValueError) as fast:
                    roughgas.hcs(**kw)
                with self.assertRaises(ValueError) as slow:
                    roughgas.hcs(**{k: np.float64(v) for k, v in kw.items()})
                self.assertEqual(str(fast.exception), str(slow.exception))
                name = next(iter(kw))
                self.assertIn(f"`{name}`", str(fast.exception))
                # a range, or (a keyword refused whatever its value) when it is allowed
                if name == "alpha11":
                    self.assertIn("invalid use of `alpha11`: only together with", str(fast.exception))
                else:
                    self.assertIn("allowed", str(fast.exception))
                _, err, status = cli("hcs", *[f"--{k.replace('_', '-')}={v}" for k, v in kw.items()], check=False)
                self.assertEqual(status, 2)
                self.assertIn(str(fast.exception), keyword_spelling(err))

    def test_other_keywords_still_go_through_clap(self):
        with self.assertRaises(TypeError):
            roughgas.hcs(alpha=0.8, bogus=1.0)
        with self.assertRaises(ValueError) as e:
            roughgas.hcs(alpha="high")
        self.assertIn("alpha", str(e.exception))
        self.assertEqual(roughgas.hcs(alpha=0.8, theory="maxwellian"), roughgas.hcs(alpha=0.8))


class EqualDensitySweepTest(unittest.TestCase):
    def test_columns_dtypes_shapes_and_the_clis_csv(self):
        # short decimals (the ends, k/8 steps) and 16-17 digit points, in one grid
        for start, stop, points in [(0.5, 4.0, 20001), (0.3, 2.5, 9), (1e-3, 7e3, 3001)]:
            with self.subTest(start=start, stop=stop, points=points):
                r = roughgas.sweep(vary="size_ratio", start=start, stop=stop, points=points, mass_law="equal_density")
                names = ["varied_size_ratio", "mass_ratio", "size_ratio", "theta", "zeta", "tau_tr", "tau_rot", "status"]
                self.assertEqual(list(r), names)
                for name, a in r.items():
                    self.assertEqual(a.shape, (points,), name)
                    self.assertEqual(a.dtype.kind, "U" if name == "status" else "f", name)
                    if name != "status":
                        self.assertEqual(a.dtype, np.float64, name)
                width = max(len(s) for s in set(r["status"].tolist()))
                self.assertEqual(r["status"].dtype, np.dtype(f"<U{width}"))
                out, _, _ = cli("sweep", "--vary", "size-ratio", "--from", repr(start), "--to", repr(stop),
                                "--points", str(points), "--mass-law", "equal-density")
                table = csv_table(out)
                for name in names:
                    assert_column_equal(self, name, table[name], r[name])


if __name__ == "__main__":
    unittest.main()
