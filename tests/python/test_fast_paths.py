"""The module's fast paths change no result (issue 23, the speed targets).

* the CLI's parser of each function is built once and reused: a call sees only its own
  keywords (nothing left over from the call before it, good or refused);
* documents become dicts directly (not through a serializer): the same values with the same
  Python types as `json.loads` of the CLI's JSON (int stays int, float float, null None);
* sweep grids derive their ends' decimals once: linear grids whose inner points are finite
  decimals and grids whose points are not, equal to the CLI's CSV bit for bit;
* word columns are written as code points into the array: the dtype numpy gives the words.

Run by .ci/python with the other tests (ROUGHGAS_BIN names the CLI of the same tree).
"""

import unittest

import roughgas
from test_roughgas import assert_column_equal, cli, cli_json, csv_table


def assert_same_types(test, got, want, path="doc"):
    """`got` equals `want` value for value and type for type (1 is not 1.0)."""
    test.assertIs(type(got), type(want), path)
    if isinstance(want, dict):
        test.assertEqual(list(got), list(want), path)
        for k in want:
            assert_same_types(test, got[k], want[k], f"{path}.{k}")
    elif isinstance(want, list):
        test.assertEqual(len(got), len(want), path)
        for i, (g, w) in enumerate(zip(got, want)):
            assert_same_types(test, g, w, f"{path}[{i}]")
    else:
        test.assertEqual(got, want, path)


class ParserReuseTest(unittest.TestCase):
    def test_each_call_sees_only_its_own_keywords(self):
        default = cli_json("hcs", "--json")
        rough = cli_json("hcs", "--json", "--alpha", "0.8", "--size-ratio", "2")
        for _ in range(3):
            self.assertEqual(roughgas.hcs(alpha=0.8, size_ratio=2.0), rough)
            # the keywords of the call before are not remembered
            self.assertEqual(roughgas.hcs(), default)
            with self.assertRaises(ValueError):
                roughgas.hcs(alpha=1.5)
            with self.assertRaises(TypeError):
                roughgas.hcs(sizeratio=2.0)
            # nor is a refused call's
            self.assertEqual(roughgas.hcs(), default)

    def test_functions_keep_their_own_parsers(self):
        want = csv_table(cli("sweep", "--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "5")[0])
        for _ in range(2):
            got = roughgas.sweep(vary="alpha", start=0.5, stop=1.0, points=5)
            for name in want:
                assert_column_equal(self, name, want[name], got[name])
            self.assertEqual(roughgas.hcs(beta=0.3), cli_json("hcs", "--json", "--beta", "0.3"))


class DocumentTypesTest(unittest.TestCase):
    def test_hcs_document_has_the_json_types(self):
        for kw, flags in [
            ({}, []),
            ({"size_ratio": 2.0, "mass_ratio": 8.0}, ["--size-ratio", "2", "--mass-ratio", "8"]),
            ({"beta": -1.0}, ["--beta", "-1"]),
            ({"concentration": 0.3}, ["--concentration", "0.3"]),
            ({"theory": "sonine"}, ["--theory", "sonine"]),
        ]:
            with self.subTest(**kw):
                assert_same_types(self, roughgas.hcs(**kw), cli_json("hcs", "--json", *flags))

    def test_mimic_document_has_the_json_types(self):
        assert_same_types(self, roughgas.mimic(size_ratio=2.0), cli_json("mimic", "--json", "--size-ratio", "2"))


class GridTest(unittest.TestCase):
    CASES = [
        # inner points finite decimals (n1 = 1000 = 2^3 5^3)
        ({"vary": "beta", "start": -1.0, "stop": 1.0, "points": 1001},
         ["--vary", "beta", "--from", "-1", "--to", "1", "--points", "1001"]),
        # some finite (k a multiple of 7 of n1 = 21), the rest by the float formula
        ({"vary": "alpha", "start": 0.3, "stop": 0.93, "points": 22},
         ["--vary", "alpha", "--from", "0.3", "--to", "0.93", "--points", "22"]),
        # equal density on finite-decimal sizes (their cubes exact decimals) and on others
        ({"vary": "size_ratio", "start": 0.5, "stop": 2.5, "points": 801, "mass_law": "equal_density"},
         ["--vary", "size-ratio", "--from", "0.5", "--to", "2.5", "--points", "801", "--mass-law", "equal-density"]),
        ({"vary": "size_ratio", "start": 0.5, "stop": 2.5, "points": 700, "mass_law": "equal_density"},
         ["--vary", "size-ratio", "--from", "0.5", "--to", "2.5", "--points", "700", "--mass-law", "equal-density"]),
        # disks: the square law
        ({"vary": "size_ratio", "start": 0.5, "stop": 2.5, "points": 401, "mass_law": "equal_density", "dimension": 2},
         ["--vary", "size-ratio", "--from", "0.5", "--to", "2.5", "--points", "401", "--mass-law", "equal-density",
          "--dimension", "2"]),
    ]

    def test_grids_equal_the_cli_bit_for_bit(self):
        for kw, flags in self.CASES:
            with self.subTest(**kw):
                got = roughgas.sweep(**kw)
                want = csv_table(cli("sweep", *flags)[0])
                self.assertEqual(list(got), list(want))
                for name in want:
                    assert_column_equal(self, name, want[name], got[name])


class WordColumnTest(unittest.TestCase):
    def test_word_columns_are_what_numpy_makes_of_the_words(self):
        import numpy as np

        for kw in [
            {"vary": "beta", "start": -1.0, "stop": 1.0, "points": 41},  # rotation_decoupled at -1
            {"vary": "alpha", "start": 0.5, "stop": 1.0, "points": 5},  # "hcs" only: <U3
            {"vary": "size_ratio", "start": 0.5, "stop": 3.0, "points": 11, "theory": "sonine"},
        ]:
            r = roughgas.sweep(**kw)
            for name, a in r.items():
                if a.dtype.kind == "U":
                    with self.subTest(name=name, **kw):
                        want = np.asarray([str(w) for w in a])
                        self.assertEqual(a.dtype, want.dtype)
                        self.assertEqual(a.shape, want.shape)
                        self.assertTrue((a == want).all())
                        self.assertTrue(a.flags["C_CONTIGUOUS"])


if __name__ == "__main__":
    unittest.main()
