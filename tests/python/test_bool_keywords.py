"""A bool given to a keyword that takes a value (`alpha=True`, `points=False`) is refused by
name: True used to become the bare flag (clap's "a value is required") and False was dropped,
so `hcs(alpha=False)` silently computed the default alpha 0.9. Switches keep their meaning
(`log=True` is `--log`, `log=False` leaves it out)."""

import unittest

import roughgas


class BoolKeywords(unittest.TestCase):
    def test_bool_for_a_value_is_refused_by_name(self):
        cases = [
            (roughgas.hcs, {"alpha": True}, "alpha"),
            (roughgas.hcs, {"alpha": False}, "alpha"),
            (roughgas.hcs, {"size_ratio": False, "mass_ratio": 2.0}, "size_ratio"),
            (roughgas.sweep, {"vary": "alpha", "start": 0.5, "stop": 0.9, "points": True}, "points"),
            (roughgas.sweep, {"vary": "alpha", "start": False, "stop": 0.9, "points": 3}, "start"),
            (roughgas.dsmc, {"hosts": True}, "hosts"),
            (roughgas.md, {"hosts": False}, "hosts"),
        ]
        for fn, kw, key in cases:
            with self.subTest(fn=fn.__name__, kw=kw):
                with self.assertRaises(TypeError) as e:
                    fn(**kw)
                msg = str(e.exception)
                self.assertIn(f"{key} takes a value", msg)
                self.assertIn(f"roughgas.{fn.__name__}()", msg)

    def test_switches_keep_their_meaning(self):
        base = {"vary": "size_ratio", "start": 1.0, "stop": 10.0, "points": 3}
        on = roughgas.sweep(log=True, **base)["size_ratio"]
        off = roughgas.sweep(log=False, **base)["size_ratio"]
        # --log spaces the points geometrically (middle sqrt(10)), without it arithmetically
        self.assertAlmostEqual(float(on[1]), 10 ** 0.5, places=12)
        self.assertAlmostEqual(float(off[1]), 5.5, places=12)


if __name__ == "__main__":
    unittest.main()
