"""The continued Maxwellian sweep (derivations/impurity-hcs.md §8) does not depend on threads:
`roughgas.sweep` on 1 and 2 rayon threads gives the same arrays bit for bit, and so does the
CLI's CSV, and the two equal each other bit for bit, over a sweep of several continuation blocks
(1024 rows each) and chunks (32768 rows), with rows continued and rows by the full route.
Run by .ci/python with ROUGHGAS_BIN naming the CLI built from the same tree.
"""
import os
import subprocess
import sys
import unittest

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("ROUGHGAS_BIN", os.path.join(ROOT, "target", "release", "roughgas"))

POINTS = 70001  # three chunks, 69 blocks, a last block of 369 rows
FLAGS = ["--vary", "size-ratio", "--from", "0.3", "--to", "4", "--points", str(POINTS),
         "--mass-law", "equal-density"]
KW = dict(vary="size_ratio", start=0.3, stop=4.0, points=POINTS, mass_law="equal_density")
COLUMNS = ["varied_size_ratio", "mass_ratio", "size_ratio", "theta", "zeta", "tau_tr", "tau_rot"]

# a child process on a given number of rayon threads: the columns' bytes on stdout
CHILD = """
import sys, roughgas
r = roughgas.sweep(vary="size_ratio", start=0.3, stop=4.0, points=%d, mass_law="equal_density")
for name in %r:
    sys.stdout.buffer.write(r[name].tobytes())
sys.stdout.buffer.write("|".join(r["status"]).encode())
""" % (POINTS, COLUMNS)


def on_threads(n, argv):
    env = dict(os.environ, RAYON_NUM_THREADS=str(n))
    return subprocess.run(argv, env=env, capture_output=True, check=True).stdout


class ThreadIndependenceTest(unittest.TestCase):
    def test_python_arrays_are_the_same_on_one_and_two_threads(self):
        one = on_threads(1, [sys.executable, "-c", CHILD])
        two = on_threads(2, [sys.executable, "-c", CHILD])
        self.assertGreater(len(one), POINTS * 8 * len(COLUMNS))
        self.assertEqual(one, two)

    def test_cli_csv_is_the_same_on_one_and_two_threads_and_equals_the_arrays(self):
        one = on_threads(1, [BIN, "sweep", *FLAGS]).decode()
        two = on_threads(2, [BIN, "sweep", *FLAGS]).decode()
        rows = lambda text: [l for l in text.splitlines() if not l.startswith("#")]
        self.assertEqual(rows(one), rows(two))
        import roughgas

        r = roughgas.sweep(**KW)
        body = rows(one)[1:]
        self.assertEqual(len(body), POINTS)
        for name_index, name in enumerate(COLUMNS):
            csv_col = np.array([float(l.split(",")[name_index]) for l in body])
            self.assertTrue(np.array_equal(csv_col.view(np.uint64), r[name].view(np.uint64)), name)
        self.assertEqual([l.split(",")[7] for l in body], list(r["status"]))


if __name__ == "__main__":
    unittest.main()
