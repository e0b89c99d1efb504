"""Session 24's new-user pass over the Python module (findings: each test failed before its fix).

Run by .ci/python with the other tests (ROUGHGAS_BIN: the CLI of the same tree).
"""

import unittest

import numpy as np

import roughgas


class ListForOneNumber(unittest.TestCase):
    """Finding: a list or tuple for a keyword of one number was joined with commas and handed
    to the flag: `hcs(size_ratio=[2.0])` ran as size_ratio=2.0 without a word, and
    `hcs(size_ratio=[2.0, 3.0])` raised ValueError "invalid float literal '2.0,3.0'" (the
    stubs say float). A list is now a TypeError naming the keyword, as Python's own calls
    refuse a wrong type; the flags of comma-separated values still take one."""

    def test_a_list_for_a_number_is_a_type_error_naming_the_keyword(self):
        for call, kw in [
            (roughgas.hcs, dict(size_ratio=[2.0])),
            (roughgas.hcs, dict(alpha=(0.5,))),
            (roughgas.hcs, dict(size_ratio=[2.0, 3.0])),
            (roughgas.sweep, dict(vary="size_ratio", start=[0.5], stop=1.0, points=2)),
            (roughgas.mimic, dict(size_ratio=np.array([2.0]).tolist())),
        ]:
            with self.assertRaises(TypeError, msg=str(kw)) as cm:
                call(**kw)
            key = next(k for k, v in kw.items() if isinstance(v, (list, tuple)))
            self.assertIn(key, str(cm.exception))
            self.assertIn("one value", str(cm.exception))

    def test_the_list_flags_still_take_lists(self):
        small = dict(hosts=100, impurities=10, collisions_per_particle=2, replicas=1, quiet=True)
        got = roughgas.dsmc(**small, size_ratios=[0.5, 2.0])
        self.assertEqual(len(got["tracers"]), 2)
        got = roughgas.dsmc(**small, initial=(1.0, 2.0, 3.0))
        self.assertFalse(got["interrupted"])


if __name__ == "__main__":
    unittest.main()
