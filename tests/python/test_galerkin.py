"""The Galerkin theory from Python (derivations/galerkin.md §6.3) against the CLI binary.

roughgas.sweep(theory="galerkin") and roughgas.hcs(theory="galerkin") run the CLI's own code
(the same sweep plan, the same ladder builder), so the comparisons are exact: every column
bit for bit with the CSV of `roughgas sweep --theory galerkin` (which prints the shortest
round-trip decimal), the hcs dict equal to the parsed `hcs --theory galerkin --json`.
Run by .ci/python like test_roughgas.py (ROUGHGAS_BIN names the CLI binary).
"""

import math
import os
import signal
import threading
import time
import unittest

import numpy as np

import roughgas
from test_roughgas import assert_column_equal, cli, cli_json, csv_table, keyword_spelling

# The interrupt tests deliver Ctrl-C as SIGINT. A shell that starts the suite in the background
# without job control leaves SIGINT ignored, and Python then installs no handler for it: the
# tests install Python's own (what an interactive session has), so that they test the module,
# not how the suite was launched.
signal.signal(signal.SIGINT, signal.default_int_handler)

# the certificate's tolerance on the largest relative change from the coarser rung (eq. 6.1)
TOLERANCE = 5e-3
STATUS_WORDS = {"converged", "not_converged", "failed"}


class GalerkinSweepTest(unittest.TestCase):
    # fig2a's equal-density line at E = 0's default resolution (K 12, P 3: ~10 ms a point;
    # E = 0 pinned, the default is E = 1 since galerkin.md §17), reaching the runaway
    # (sigma1/sigma2 2.5: not converged there), and a coarser ladder along alpha (the host
    # changes at every point: its ladder solved per point)
    CASES = [
        ({"vary": "size_ratio", "start": 0.3, "stop": 2.5, "points": 9, "log": True, "mass_law": "equal_density",
          "galerkin_orientation": 0},
         ["--vary", "size-ratio", "--from", "0.3", "--to", "2.5", "--points", "9", "--log", "--mass-law", "equal-density",
          "--galerkin-orientation", "0"]),
        ({"vary": "alpha", "start": 0.6, "stop": 1.0, "points": 5, "size_ratio": 1.3, "mass_ratio": 2.0,
          "galerkin_spin_nodes": 8, "galerkin_laguerre": 2, "galerkin_decades": 2.5, "galerkin_orientation": 0},
         ["--vary", "alpha", "--from", "0.6", "--to", "1", "--points", "5", "--size-ratio", "1.3",
          "--mass-ratio", "2", "--galerkin-spin-nodes", "8", "--galerkin-laguerre", "2", "--galerkin-decades", "2.5",
          "--galerkin-orientation", "0"]),
    ]

    def test_columns_equal_the_cli_csv_bit_for_bit(self):
        for kw, flags in self.CASES:
            with self.subTest(kw=kw):
                got = roughgas.sweep(theory="galerkin", **kw)
                want = csv_table(cli("sweep", "--theory", "galerkin", *flags)[0])
                # the CLI's columns, in its order (galerkin_status, galerkin_change,
                # galerkin_change_in last: the quantity that change is of, newuser21)
                self.assertEqual(list(got), list(want))
                self.assertEqual(list(got)[-3:], ["galerkin_status", "galerkin_change", "galerkin_change_in"])
                n = kw["points"]
                for name, fields in want.items():
                    a = got[name]
                    self.assertEqual(a.shape, (n,), name)
                    if name in ("status", "galerkin_status", "galerkin_change_in"):
                        self.assertEqual(a.dtype.kind, "U", name)
                    else:
                        self.assertEqual(a.dtype, np.float64, name)
                    assert_column_equal(self, name, fields, a)

    def test_status_is_the_certificate_of_the_change(self):
        # eq. 6.1: converged exactly where the change from the coarser rung is below the
        # tolerance; failed rows have no ratios; the runaway end (2.5) is not certified
        got = roughgas.sweep(theory="galerkin", **self.CASES[0][0])
        self.assertLessEqual(set(got["galerkin_status"]), STATUS_WORDS)
        for st, ch, tr in zip(got["galerkin_status"], got["galerkin_change"], got["tau_tr"]):
            if st == "converged":
                self.assertLess(ch, TOLERANCE)
            elif st == "not_converged":
                self.assertTrue(math.isnan(ch) or ch >= TOLERANCE)
            else:
                self.assertTrue(math.isnan(tr))
        self.assertNotEqual(got["galerkin_status"][-1], "converged")

    def test_identical_impurity_has_ratios_one(self):
        # an impurity identical to the host (same mass, size, kappa, coefficients) is the host:
        # T1tr/T2tr = T1rot/T2rot = 1 at every alpha. Error estimate: the impurity's null vector
        # is computed, not copied, from a projected system whose floating-point floor is
        # ~1e-12 relatively (galerkin.md §6.2); 1e-9 leaves three decades, a 2 % error fails
        got = roughgas.sweep(theory="galerkin", vary="alpha", start=0.6, stop=1.0, points=5,
                             size_ratio=1.0, mass_ratio=1.0, galerkin_orientation=0)
        for name in ("tau_tr", "tau_rot"):
            np.testing.assert_allclose(got[name], 1.0, rtol=1e-9, err_msg=name)
        self.assertEqual(list(got["galerkin_status"]), ["converged"] * 5)

    def test_row_equals_hcs(self):
        # the sweep's host ladder solved once at the first point and hcs()'s own ladder: the
        # same numbers (the shared host is the same host)
        kw = dict(self.CASES[0][0], points=3)
        got = roughgas.sweep(theory="galerkin", **kw)
        for k in range(3):
            s = float(got["size_ratio"][k])
            d = roughgas.hcs(theory="galerkin", size_ratio=s, mass_ratio=float(got["mass_ratio"][k]),
                             galerkin_orientation=0)
            self.assertEqual(got["tau_tr"][k], d["impurity"]["tau_tr"])
            self.assertEqual(got["tau_rot"][k], d["impurity"]["tau_rot"])
            self.assertEqual(got["theta"][k], d["host"]["theta"])

    def test_keyboard_interrupt_keeps_the_points_done(self):
        # 4000 points at ~10 ms each (E = 0 pinned; tens of seconds on 2 threads); SIGINT after
        # 0.5 s: the sweep stops between chunks of one line block (8 points) a thread, the
        # partial dict holds the rows done
        total = 4000
        timer = threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT))
        t0 = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt) as c:
                roughgas.sweep(theory="galerkin", vary="size_ratio", start=0.3, stop=2.5, points=total,
                               mass_law="equal_density", galerkin_orientation=0)
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - t0, 5.0)
        part = c.exception.partial
        n = part["size_ratio"].shape[0]
        self.assertLess(n, total)
        for name, a in part.items():
            self.assertEqual(a.shape, (n,), name)
        self.assertLessEqual(set(part["galerkin_status"]), STATUS_WORDS)
        if n:
            d = roughgas.hcs(theory="galerkin", size_ratio=float(part["size_ratio"][n - 1]),
                             mass_ratio=float(part["mass_ratio"][n - 1]), galerkin_orientation=0)
            self.assertEqual(part["tau_rot"][n - 1], d["impurity"]["tau_rot"])


class GalerkinErrorsTest(unittest.TestCase):
    BAD = [
        ("galerkin_laguerre", 1, "[2, 6]"),
        ("galerkin_laguerre", 7, "[2, 6]"),
        ("galerkin_spin_nodes", 5, "[6, 64]"),
        ("galerkin_spin_nodes", 65, "[6, 64]"),
        ("galerkin_decades", 0.5, "[1, 8]"),
        ("galerkin_orientation", 2, "[0, 1]"),
    ]

    def test_bad_keyword_raises_value_error_naming_it_and_its_range(self):
        sweep = {"vary": "size_ratio", "start": 1.0, "stop": 2.0, "points": 2}
        for key, value, allowed in self.BAD:
            flag = "--" + key.replace("_", "-")
            _, err, status = cli("hcs", "--theory", "galerkin", flag, str(value), check=False)
            self.assertEqual(status, 2, key)
            for fn, kw in ((roughgas.hcs, {}), (roughgas.sweep, sweep)):
                with self.subTest(fn=fn.__name__, key=key, value=value):
                    with self.assertRaises(ValueError) as c:
                        fn(theory="galerkin", **kw, **{key: value})
                    msg = str(c.exception)
                    self.assertIn(key, msg)
                    self.assertIn(allowed, msg)
                    # the CLI's message, flags spelled as keywords
                    self.assertIn(keyword_spelling(err.strip().removeprefix("roughgas: error: ")), msg)

    def test_disks_are_refused(self):
        for fn, kw in ((roughgas.hcs, {}), (roughgas.sweep, {"vary": "alpha", "start": 0.8, "stop": 0.9, "points": 2})):
            with self.assertRaises(ValueError) as c:
                fn(theory="galerkin", dimension=2, **kw)
            self.assertIn("dimension", str(c.exception))


class GalerkinHcsTest(unittest.TestCase):
    def test_document_equals_the_cli_json(self):
        kw = {"size_ratio": 1.4, "mass_ratio": 2.744, "alpha": 0.8}
        got = roughgas.hcs(theory="galerkin", **kw)
        want = cli_json("hcs", "--theory", "galerkin", "--size-ratio", "1.4", "--mass-ratio", "2.744",
                        "--alpha", "0.8", "--json")
        self.assertEqual(got, want)

    def test_solve_releases_the_gil(self):
        # K 32, P 5 at E = 0 (pinned, galerkin.md §17): 0.1-1 s (K 28, P 4 then K 32, P 5) as the
        # machine's speed goes; below 0.3 s the next rung up is taken (K 36, then 40; ~0.6 s on
        # a fast phase of the 2-core machine), so that the call is long against the switch
        # interval whatever the machine. A Python thread counts while it
        # runs. Its rate alone is measured first (the main thread asleep); with the GIL held
        # through the solve it would count only in the switch intervals around the call (a
        # few times 5 ms against ~1 s: ~1 % of rate x seconds); released, at a large share of
        # its rate (two cores shared with the solve). The threshold 10 % lies between.
        count = [0]
        stop = threading.Event()

        def spin():
            while not stop.is_set():
                count[0] += 1

        t = threading.Thread(target=spin)
        t.start()
        try:
            c0 = count[0]
            time.sleep(0.3)
            rate = (count[0] - c0) / 0.3
            for spin_nodes in (32, 36, 40):
                a0 = count[0]
                t0 = time.monotonic()
                d = roughgas.hcs(theory="galerkin", galerkin_spin_nodes=spin_nodes, galerkin_laguerre=5,
                                 galerkin_orientation=0)
                seconds = time.monotonic() - t0
                a1 = count[0]
                if seconds >= 0.3:
                    break
        finally:
            stop.set()
            t.join()
        self.assertIn("convergence", d)
        self.assertGreater(seconds, 0.2)
        self.assertGreater(a1 - a0, 0.1 * rate * seconds, f"rate {rate:.3g}/s over {seconds:.2f} s")

    def test_keyboard_interrupt_stops_between_rungs(self):
        # K 36, P 6 at E = 0 (pinned, galerkin.md §17): the coarse rung is (K 32, P 5), the fine one (36, 6) costs ~30x more
        # (0.2 s and ~10 s on the idle 2-core CI machine). Timed against this machine, not a
        # constant: t_c = a whole call at (32, 5), i.e. its rungs (28, 4) + (32, 5), bounds the
        # coarse rung from above. SIGINT at 0.3 t_c falls before the fine rung starts, so the
        # call must return after at most the coarse rung (< t_c) plus the watcher's latency,
        # never after the fine rung (~30 t_c): KeyboardInterrupt with .partial None
        t = time.monotonic()
        roughgas.hcs(theory="galerkin", galerkin_spin_nodes=32, galerkin_laguerre=5, galerkin_orientation=0)
        t_c = time.monotonic() - t
        timer = threading.Timer(0.3 * t_c, os.kill, (os.getpid(), signal.SIGINT))
        t0 = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt) as c:
                roughgas.hcs(theory="galerkin", galerkin_spin_nodes=36, galerkin_laguerre=6, galerkin_orientation=0)
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - t0, 3.0 * t_c + 0.5)
        self.assertIsNone(c.exception.partial)
        # the library's interrupt flag is cleared: the next call answers
        self.assertIn("convergence", roughgas.hcs(theory="galerkin", galerkin_orientation=0))


if __name__ == "__main__":
    unittest.main()
