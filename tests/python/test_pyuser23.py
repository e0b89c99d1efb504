"""Session 23's new-user pass over the Python module (findings: each test failed before its fix).

Run by .ci/python with the other tests (ROUGHGAS_BIN: the CLI of the same tree). Ctrl-C is
delivered as SIGINT to the process from a timer thread, as a user's Ctrl-C reaches the main
thread; the runs it stops are long enough (seconds to minutes) that an unstopped run fails the
time bound by a wide margin.
"""

import os
import signal
import subprocess
import threading
import time
import unittest

import numpy as np

import roughgas

# as test_roughgas.py: Python's own SIGINT handler, whatever the suite was started from
signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("ROUGHGAS_BIN", os.path.join(ROOT, "target", "release", "roughgas"))


def cli_csv(*args):
    """The CLI's CSV (comment lines dropped) as (header, rows of fields)."""
    out = subprocess.run([BIN, *args], capture_output=True, text=True, check=True).stdout
    lines = [l for l in out.splitlines() if not l.startswith("#")]
    return lines[0].split(","), [l.split(",") for l in lines[1:]]


def assert_rows_equal(test, cols, header, rows):
    """`cols` (a dict of arrays) equal to the CLI's `rows` bit for bit (NaN: empty field)."""
    test.assertEqual(list(cols), header)
    for j, name in enumerate(header):
        a = cols[name]
        test.assertEqual(len(a), len(rows), name)
        if a.dtype.kind == "f":
            b = np.array([float(r[j]) if r[j] else np.nan for r in rows])
            np.testing.assert_array_equal(a, b, err_msg=name)
        else:
            test.assertEqual(list(a), [r[j] for r in rows], name)


def sigint_after(seconds):
    t = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    t.start()
    return t


class CtrlCWithTwoThreads(unittest.TestCase):
    """Finding 1: the library's interrupt flag is the process's one. A Ctrl-C (received by the
    main thread's call) stopped a run in another thread too, which then returned its partial
    result as if it were the whole run; and the other run's end cleared the flag before the
    main thread's run had seen it, which then ran on to its end (minutes)."""

    def test_both_runs_stop_and_both_raise_with_their_partial_results(self):
        worker = {}

        def work():
            try:
                worker["returned"] = roughgas.dsmc(
                    hosts=2000, impurities=200, collisions_per_particle=200000,
                    replicas=1, quiet=True)
            except KeyboardInterrupt as e:
                worker["raised"] = e
            worker["t"] = time.monotonic()

        th = threading.Thread(target=work)
        th.start()
        time.sleep(0.3)
        sigint_after(0.5)
        t0 = time.monotonic()
        with self.assertRaises(KeyboardInterrupt) as main:
            # ~10^2 s unstopped
            roughgas.md(hosts=2000, impurities=20, collisions_per_particle=100000, quiet=True)
        t_main = time.monotonic() - t0
        th.join(120)
        self.assertFalse(th.is_alive(), "the other thread's run did not stop")
        self.assertLess(t_main, 10.0, "the main thread's run did not stop on Ctrl-C")
        self.assertTrue(main.exception.partial["interrupted"])
        self.assertFalse("returned" in worker, "a partial run came back as a whole one")
        e = worker["raised"]
        self.assertTrue(e.partial["interrupted"])
        self.assertIn("another thread", str(e))
        self.assertLess(worker["t"] - t0, 10.0)
        # the next call is not stopped by the old request
        r = roughgas.dsmc(hosts=200, impurities=20, collisions_per_particle=5, replicas=1,
                          quiet=True)
        self.assertFalse(r.get("interrupted", False))

    def test_same_seed_same_numbers_from_two_threads(self):
        kw = dict(hosts=500, impurities=100, collisions_per_particle=50, replicas=2, seed=11,
                  quiet=True)
        alone = roughgas.dsmc(**kw)
        out = [None, None]

        def run(i):
            out[i] = roughgas.dsmc(**kw)

        ths = [threading.Thread(target=run, args=(i,)) for i in range(2)]
        for t in ths:
            t.start()
        for t in ths:
            t.join()
        for o in out:
            for k in ("theta", "tau_tr", "tau_rot"):
                self.assertEqual(o[k], alone[k])
            np.testing.assert_array_equal(o["series"]["theta"], alone["series"]["theta"])


class SonineSweepCtrlC(unittest.TestCase):
    """Finding 2: a Sonine sweep (5-30 ms a point) ran in the CLI's chunks of 32768 points in
    tasks of 1024: below 1024 points one task on one thread, and Ctrl-C waited for the whole
    sweep and then raised KeyboardInterrupt without `.partial` (the points lost)."""

    def test_stops_within_a_second_with_the_points_done(self):
        sigint_after(0.5)
        t0 = time.monotonic()
        with self.assertRaises(KeyboardInterrupt) as cm:
            # 600 points: 15-20 s of work on one thread
            roughgas.sweep(vary="alpha", start=0.1, stop=1, points=600, theory="sonine")
        self.assertLess(time.monotonic() - t0, 3.0)
        part = cm.exception.partial
        k = len(part["alpha"])
        self.assertGreater(k, 0)
        self.assertLess(k, 600)
        # the grid's first k values (a Maxwellian sweep's, milliseconds), and three rows
        # against hcs() at their alpha (the CLI's whole Sonine sweep takes 15-20 s)
        grid = roughgas.sweep(vary="alpha", start=0.1, stop=1, points=600)["alpha"]
        np.testing.assert_array_equal(part["alpha"], grid[:k])
        for i in (0, k // 2, k - 1):
            d = roughgas.hcs(theory="sonine", alpha=float(part["alpha"][i]))
            self.assertEqual(part["status"][i], d["impurity"]["status"])
            for col, (who, key) in {"theta": ("host", "theta"), "zeta": ("host", "zeta"),
                                    "tau_tr": ("impurity", "tau_tr"),
                                    "tau_rot": ("impurity", "tau_rot")}.items():
                want = d[who].get(key)
                # (a row and hcs() agree to the solver tolerance, not bit for bit: 2e-12 seen;
                # the arrays equal the CLI's CSV bit for bit: the test below)
                np.testing.assert_allclose(part[col][i], np.nan if want is None else want,
                                           rtol=1e-9, atol=0)

    def test_arrays_equal_the_cli_in_the_new_tasks(self):
        for extra in ([], ["--dimension", "2"], ["--sonine-level", "linear"]):
            kw = {}
            if extra:
                kw[extra[0][2:].replace("-", "_")] = int(extra[1]) if extra[1].isdigit() else extra[1]
            s = roughgas.sweep(vary="size_ratio", start=0.5, stop=2, points=37, theory="sonine", **kw)
            header, rows = cli_csv("sweep", "--vary", "size-ratio", "--from", "0.5", "--to", "2",
                                   "--points", "37", "--theory", "sonine", *extra)
            assert_rows_equal(self, s, header, rows)


class MimicCurveCtrlC(unittest.TestCase):
    """Finding 3: a mimic curve (up to 10^5 points, ~0.15 ms each: 15-25 s) ignored Ctrl-C to
    its end, then raised KeyboardInterrupt without `.partial`."""

    def test_stops_promptly_with_the_points_done(self):
        sigint_after(0.5)
        t0 = time.monotonic()
        with self.assertRaises(KeyboardInterrupt) as cm:
            roughgas.mimic(start=0.5, stop=3, points=100000)
        self.assertLess(time.monotonic() - t0, 2.0)
        part = cm.exception.partial
        k = len(part["size_ratio"])
        self.assertGreater(k, 0)
        self.assertLess(k, 100000)
        # the rows done are the curve's (the CLI's whole curve takes 15-25 s: three rows
        # checked against the one-point documents at their size ratios)
        for i in (0, k // 2, k - 1):
            d = roughgas.mimic(size_ratio=float(part["size_ratio"][i]))
            for key in ("mass_ratio", "tau_tr", "tau_rot"):
                self.assertEqual(part[key][i], d[key], (i, key))

    def test_whole_curve_still_equals_the_cli(self):
        c = roughgas.mimic(start=0.5, stop=3, points=300, dimension=2)
        header, rows = cli_csv("mimic", "--from", "0.5", "--to", "3", "--points", "300",
                               "--dimension", "2")
        assert_rows_equal(self, c, header, rows)


class SonineStatusWordsDocumented(unittest.TestCase):
    """Finding 4: help(roughgas.sweep) and the README listed the status words hcs, no_hcs,
    rotation_decoupled, invalid; a Sonine sweep's status is the Sonine impurity's
    (no_host_hcs, no_maxwellian_hcs, no_convergence), its host_status and trust words were
    not listed either."""

    def test_every_word_a_sonine_sweep_gives_is_in_the_docstring(self):
        doc = roughgas.sweep.__doc__
        # alpha from 0.05 (no host Sonine HCS) to 1; size ratios into the runaway
        seen = set()
        for kw in (dict(vary="alpha", start=0.05, stop=1, points=12),
                   dict(vary="size_ratio", start=0.3, stop=3, points=12)):
            s = roughgas.sweep(theory="sonine", **kw)
            for col in ("status", "host_status", "trust"):
                seen |= {(col, w) for w in s[col] if w}
        self.assertIn(("status", "no_host_hcs"), seen)
        for col, w in sorted(seen):
            self.assertIn(f'"{w}"', doc, (col, w))


class SceneOfTheWrongType(unittest.TestCase):
    """Finding 5: scene=123 was taken as the file name "123" (ValueError "No such file")."""

    def test_a_number_is_a_type_error_naming_scene(self):
        for bad in (123, 1.5, [1, 2]):
            with self.assertRaises(TypeError) as cm:
                roughgas.hcs(scene=bad)
            self.assertIn("scene", str(cm.exception))
            self.assertIn("path", str(cm.exception))
        with self.assertRaises(TypeError):
            roughgas.sweep(vary="alpha", start=0, stop=1, points=3, scene=7)
        # a path and a dict still work (a missing file: the CLI's ValueError)
        self.assertEqual(roughgas.hcs(scene=roughgas.load_scene())["host"],
                         roughgas.hcs()["host"])
        with self.assertRaises(ValueError):
            roughgas.hcs(scene="/nonexistent/scene.toml")


class NumpyIntegers(unittest.TestCase):
    """Finding 6: a numpy integer keyword went through float: dimension=np.int64(2) became
    "2.0" and was refused ("invalid digit"), and seed=np.int64(2**62 + 1) was rounded to
    2**62 without a word (another run than asked for)."""

    def test_dimension_and_counts_from_numpy(self):
        self.assertEqual(roughgas.hcs(dimension=np.int64(2))["impurity"],
                         roughgas.hcs(dimension=2)["impurity"])
        self.assertEqual(roughgas.hcs(dimension=np.int32(2))["host"],
                         roughgas.hcs(dimension=2)["host"])
        s = roughgas.sweep(vary="alpha", start=0.5, stop=1, points=np.uint16(5), dimension=np.int8(2))
        t = roughgas.sweep(vary="alpha", start=0.5, stop=1, points=5, dimension=2)
        for k in t:
            np.testing.assert_array_equal(s[k], t[k])

    def test_seed_keeps_every_digit(self):
        kw = dict(hosts=100, impurities=10, collisions_per_particle=2, replicas=1, quiet=True)
        for seed in (2**62 + 1, 2**64 - 1):
            a = roughgas.dsmc(seed=np.uint64(seed), **kw)
            b = roughgas.dsmc(seed=seed, **kw)
            self.assertEqual(a["provenance"]["seed"], seed)
            self.assertEqual(a["theta"], b["theta"])

    def test_numpy_bool_is_refused_as_a_bool(self):
        with self.assertRaises(TypeError) as cm:
            roughgas.hcs(dimension=np.True_)
        self.assertIn("dimension", str(cm.exception))


class SweepSizeLimitInPythonTerms(unittest.TestCase):
    """Finding 7: past 6250000 points without force the refusal said "this sweep would write
    about 160 GB of CSV": Python writes no CSV."""

    def test_refusal_speaks_of_arrays_and_force(self):
        with self.assertRaises(ValueError) as cm:
            roughgas.sweep(vary="alpha", start=0, stop=1, points=10**9)
        msg = str(cm.exception)
        self.assertNotIn("would write", msg)
        self.assertIn("`points`", msg)
        self.assertIn("6250000", msg)
        self.assertIn("force=True", msg)
        self.assertIn("arrays", msg)
        # the other checks come first, as the CLI's: a range error is still the range error
        with self.assertRaises(ValueError) as cm:
            roughgas.sweep(vary="alpha", start=0, stop=1, points=10**12)
        self.assertIn("[1, 1e9]", str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            roughgas.sweep(vary="alpha", start=0, stop=2, points=10**9)
        self.assertIn("`stop", str(cm.exception))


if __name__ == "__main__":
    unittest.main()
