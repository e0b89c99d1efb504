"""roughgas.hcs(theory="galerkin") solves its ladder rung by rung (to stop between rungs on
Ctrl-C); each rung must start at the previous rung's ratios as the CLI's whole-ladder solve does
(derivations/galerkin.md eq. 13.8), or the Python and CLI answers differ where the start matters:
at an unconverged heavy point (sigma1/sigma2 2.5 at E = 0 they differed by 0.1 % in tau_tr) and
at the runaway with E = 1. Compared bit for bit with `hcs --theory galerkin --json`."""

import json
import os
import subprocess
import unittest

import roughgas

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("ROUGHGAS_BIN", os.path.join(ROOT, "target", "release", "roughgas"))


def cli_hcs(*flags):
    out = subprocess.run([BIN, "hcs", "--theory", "galerkin", "--json", *flags],
                         capture_output=True, text=True, check=True).stdout
    return json.loads(out)


class GalerkinRungs(unittest.TestCase):
    def test_python_ladder_equals_the_cli_ladder(self):
        for s, e in [(2.5, 0), (1.5, 1)]:
            with self.subTest(size_ratio=s, orientation=e):
                flags = ["--size-ratio", repr(s), "--mass-ratio", repr(s ** 3),
                         "--galerkin-orientation", str(e)]
                want = cli_hcs(*flags)
                got = roughgas.hcs(theory="galerkin", size_ratio=s, mass_ratio=s ** 3,
                                   galerkin_orientation=e)
                self.assertEqual(got["impurity"], want["impurity"])
                self.assertEqual(got["host"], want["host"])
                self.assertEqual(got["convergence"], want["convergence"])


if __name__ == "__main__":
    unittest.main()
