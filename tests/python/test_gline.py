"""The Galerkin line from Python (derivations/galerkin.md §16): roughgas.sweep(theory="galerkin")
solves its points in line blocks of 8 counted from the first point (eq. 16.1), so its arrays do
not depend on the number of rayon threads, and a point inside a block (its coarse rung started
from its neighbours, eq. 16.2) is the point alone (eq. 16.3): equal to roughgas.hcs to the bit.
Run by .ci/python (ROUGHGAS_BIN names the CLI binary, not used here).
"""

import os
import subprocess
import sys
import unittest

import roughgas

# 21 points: blocks of 8, 8, 5; chunks of 8 points on 1 thread, 16 on 2
SWEEP = dict(theory="galerkin", vary="size_ratio", start=0.5, stop=1.6, points=21,
             mass_law="equal_density")

CHILD = """
import pickle, sys, roughgas
d = roughgas.sweep(**%r)
sys.stdout.buffer.write(pickle.dumps({k: v.tolist() for k, v in d.items()}))
""" % (SWEEP,)


def sweep_on(threads):
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    out = subprocess.run([sys.executable, "-c", CHILD], env=env, capture_output=True, check=True)
    import pickle
    return pickle.loads(out.stdout)


class GalerkinLineTest(unittest.TestCase):
    def test_arrays_do_not_depend_on_the_threads(self):
        one, two = sweep_on(1), sweep_on(2)
        self.assertEqual(sorted(one), sorted(two))
        for name in one:
            # bit for bit (NaN where not formed compares by repr)
            self.assertEqual([repr(x) for x in one[name]], [repr(x) for x in two[name]], name)

    def test_a_point_inside_a_block_is_the_point_alone(self):
        got = roughgas.sweep(**SWEEP)
        for k in (5, 13, 20):
            d = roughgas.hcs(theory="galerkin", size_ratio=float(got["size_ratio"][k]),
                             mass_ratio=float(got["mass_ratio"][k]))
            self.assertEqual(got["tau_tr"][k], d["impurity"]["tau_tr"], k)
            self.assertEqual(got["tau_rot"][k], d["impurity"]["tau_rot"], k)


if __name__ == "__main__":
    unittest.main()
