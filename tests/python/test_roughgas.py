"""Tests of the Python module `roughgas` against the CLI binary (issue 23).

Run by .ci/python (after `pip install .`), with ROUGHGAS_BIN naming the CLI binary built from
the same tree (default: target/release/roughgas). The module and the CLI share their code
(src/python/ parses the keywords with the CLI's own argument types and returns the CLI's
reports), so every comparison is exact: the JSON documents equal as parsed values (floats
bit for bit, the CLI prints the shortest round-trip decimal), the CSV columns equal the
arrays element by element (NaN where a field is empty). Wall-clock timings inside the
reports (`timing`, `wall_seconds`, `collisions_per_second`, `event_costs`) are the only fields that differ
between two runs of the same simulation, and they are removed before comparing.
"""

import csv
import io
import json
import math
import os
import signal
import subprocess
import threading
import time
import unittest

import numpy as np

import roughgas

# The interrupt tests deliver Ctrl-C as SIGINT. A shell that starts the suite in the background
# without job control leaves SIGINT ignored, and Python then installs no handler for it: the
# tests install Python's own (what an interactive session has), so that they test the module,
# not how the suite was launched.
signal.signal(signal.SIGINT, signal.default_int_handler)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BIN = os.environ.get("ROUGHGAS_BIN", os.path.join(ROOT, "target", "release", "roughgas"))

# report keys that hold wall-clock measurements (they differ between any two runs of the CLI
# itself; found by diffing two CLI runs of the same simulation)
TIMING_KEYS = {"timings", "wall_seconds", "collisions_per_second", "event_costs"}


def cli(*args, check=True):
    """Run the CLI; return (stdout, stderr, status)."""
    p = subprocess.run([BIN, *args], capture_output=True, text=True)
    if check and p.returncode != 0:
        raise AssertionError(f"roughgas {' '.join(args)}: {p.returncode}\n{p.stderr}")
    return p.stdout, p.stderr, p.returncode


def cli_json(*args):
    return json.loads(cli(*args)[0])


def without_timings(v):
    """The document without wall-clock fields (the only run-to-run differences)."""
    if isinstance(v, dict):
        return {k: without_timings(x) for k, x in v.items() if k not in TIMING_KEYS}
    if isinstance(v, list):
        return [without_timings(x) for x in v]
    return v


def csv_table(text):
    """Columns of a CLI CSV (comment lines skipped): name -> list of fields (str)."""
    rows = [line for line in text.splitlines() if not line.startswith("#")]
    reader = csv.reader(io.StringIO("\n".join(rows)))
    header = next(reader)
    cols = {h: [] for h in header}
    for row in reader:
        for h, f in zip(header, row):
            cols[h].append(f)
    return cols


def assert_column_equal(test, name, fields, array):
    """A CSV column equals an array: numbers bit for bit (empty field = NaN), words equal."""
    test.assertEqual(len(fields), len(array), name)
    if array.dtype == np.float64:
        want = np.array([float(f) if f != "" else math.nan for f in fields])
        same = (want == array) | (np.isnan(want) & np.isnan(array))
        bad = np.flatnonzero(~same)
        test.assertEqual(bad.size, 0, f"{name}: first differing row {bad[:1]}")
    else:
        test.assertEqual(list(array), fields, name)


def keyword_spelling(message):
    """The CLI's message as the module words it: `--mass-ratio` -> `mass_ratio`."""
    import re

    def rename(m):
        flag = m.group(1)
        return {"from": "start", "to": "stop"}.get(flag, flag.replace("-", "_"))

    return re.sub(r"--([a-z][a-z0-9-]*)", rename, message)


class HcsTest(unittest.TestCase):
    CASES = [
        {},
        {"size_ratio": 2.0, "mass_ratio": 8.0},
        {"alpha": 0.7, "beta": 0.3, "kappa1": 0.1},
        {"beta": -1.0},  # rotation decoupled: tau_rot undefined
        {"alpha12": 0.2, "beta12": 0.95, "mass_ratio": 0.05},
        {"theory": "sonine"},
        {"theory": "sonine", "sonine_level": "linear", "size_ratio": 1.5},
        {"concentration": 0.3, "alpha11": 0.7},
        # the Galerkin document (derivations/galerkin.md), at a cheap ladder (K 6, P 2)
        {"theory": "galerkin", "galerkin_spin_nodes": 6, "galerkin_laguerre": 2, "size_ratio": 1.4, "mass_ratio": 2.744},
    ]

    @staticmethod
    def flags(kw):
        out = []
        for k, v in kw.items():
            out += [f"--{k.replace('_', '-')}", str(v)]
        return out

    def test_same_document_as_cli_json(self):
        for kw in self.CASES:
            with self.subTest(**kw):
                self.assertEqual(roughgas.hcs(**kw), cli_json("hcs", "--json", *self.flags(kw)))

    def test_every_root_is_there(self):
        d = roughgas.hcs(size_ratio=2.0, mass_ratio=8.0)
        cli_roots = cli_json("hcs", "--json", "--size-ratio", "2", "--mass-ratio", "8")
        self.assertEqual(d["impurity"]["branches"], cli_roots["impurity"]["branches"])
        self.assertGreaterEqual(len(d["impurity"]["branches"]), 1)

    def test_identical_impurity_has_ratios_one(self):
        # the default scene's impurity is the host itself: both ratios are 1 (impurity-hcs.md
        # §5), to the round-off of the quartic's roots (the crate's own bound, 1e-12)
        for kw in [{}, {"alpha": 0.6, "beta": 0.4, "kappa": 0.25}]:
            imp = roughgas.hcs(**kw)["impurity"]
            self.assertAlmostEqual(imp["tau_tr"], 1.0, delta=1e-12)
            self.assertAlmostEqual(imp["tau_rot"], 1.0, delta=1e-12)

    def test_bad_parameters_raise_the_cli_message(self):
        for kw, flags in [
            ({"size_ratio": -1.0}, ["--size-ratio", "-1"]),
            ({"alpha": 1.5}, ["--alpha", "1.5"]),
            ({"kappa2": 0.9}, ["--kappa2", "0.9"]),
            ({"alpha11": 0.5}, ["--alpha11", "0.5"]),
            ({"concentration": 1.0}, ["--concentration", "1"]),
        ]:
            with self.subTest(**kw):
                _, err, status = cli("hcs", *flags, check=False)
                self.assertEqual(status, 2)
                with self.assertRaises(ValueError) as c:
                    roughgas.hcs(**kw)
                want = keyword_spelling(err.strip().removeprefix("roughgas: error: ").removeprefix("error: "))
                self.assertIn(str(c.exception), want)
                self.assertIn(next(iter(kw)), str(c.exception))

    def test_unknown_keyword_is_a_type_error(self):
        with self.assertRaises(TypeError) as c:
            roughgas.hcs(sizeratio=2.0)
        self.assertIn("sizeratio", str(c.exception))
        with self.assertRaises(TypeError):
            roughgas.hcs(json=True)

    def test_bad_word_is_a_value_error(self):
        with self.assertRaises(ValueError) as c:
            roughgas.hcs(theory="exact")
        self.assertIn("exact", str(c.exception))
        self.assertIn("`theory`: allowed maxwellian, sonine, galerkin", str(c.exception))

    def test_value_clap_refuses_names_the_keyword_and_its_range(self):
        # it named clap's value name: "invalid value 'x' for 'alpha <ALPHA>'"
        with self.assertRaises(ValueError) as c:
            roughgas.hcs(alpha="x")
        msg = str(c.exception)
        self.assertIn("invalid value 'x' for `alpha`", msg)
        self.assertIn("[0, 1]", msg)
        self.assertNotIn("<ALPHA>", msg)
        _, err, status = cli("hcs", "--alpha", "x", check=False)
        self.assertEqual(status, 2)
        self.assertIn(msg.removeprefix("roughgas.hcs(): "), keyword_spelling(err))
        with self.assertRaises(ValueError) as c:
            roughgas.sweep(vary="alpha", start=0.5, stop=1.0, points=1.5)
        self.assertIn("for `points`: `1.5` is not a whole number", str(c.exception))
        self.assertNotIn("<POINTS>", str(c.exception))

    def test_missing_keyword_is_named_as_the_keyword(self):
        # it said "the following required arguments were not provided: stop <TO>" (a ValueError
        # naming clap's value name); a missing keyword is a TypeError, as Python's own
        with self.assertRaises(TypeError) as c:
            roughgas.sweep(vary="size_ratio", start=0.5)
        msg = str(c.exception)
        self.assertEqual(msg, "roughgas.sweep(): missing required keyword argument `stop`")
        with self.assertRaises(TypeError) as c:
            roughgas.sweep(vary="size_ratio")
        self.assertIn("`start`, `stop`", str(c.exception))


class SweepTest(unittest.TestCase):
    CASES = [
        ({"vary": "alpha", "start": 0.5, "stop": 1.0, "points": 3001},
         ["--vary", "alpha", "--from", "0.5", "--to", "1", "--points", "3001"]),
        ({"vary": "size_ratio", "start": 0.5, "stop": 4.0, "points": 20001, "mass_law": "equal_density"},
         ["--vary", "size-ratio", "--from", "0.5", "--to", "4", "--points", "20001", "--mass-law", "equal-density"]),
        ({"vary": "beta", "start": -1.0, "stop": 1.0, "points": 2001},
         ["--vary", "beta", "--from", "-1", "--to", "1", "--points", "2001"]),
        ({"vary": "mass_ratio", "start": 0.01, "stop": 100.0, "points": 301, "log": True},
         ["--vary", "mass-ratio", "--from", "0.01", "--to", "100", "--points", "301", "--log"]),
        ({"vary": "concentration", "start": 0.01, "stop": 0.99, "points": 99, "size_ratio": 2.0},
         ["--vary", "concentration", "--from", "0.01", "--to", "0.99", "--points", "99", "--size-ratio", "2"]),
        ({"vary": "alpha12", "start": 0.5, "stop": 1.0, "points": 51, "concentration": 0.3, "alpha11": 0.7},
         ["--vary", "alpha12", "--from", "0.5", "--to", "1", "--points", "51", "--concentration", "0.3", "--alpha11", "0.7"]),
        ({"vary": "size_ratio", "start": 0.5, "stop": 3.0, "points": 101, "theory": "sonine"},
         ["--vary", "size-ratio", "--from", "0.5", "--to", "3", "--points", "101", "--theory", "sonine"]),
        ({"vary": "kappa1", "start": 0.05, "stop": 0.66, "points": 41, "beta12": 0.5},
         ["--vary", "kappa1", "--from", "0.05", "--to", "0.66", "--points", "41", "--beta12", "0.5"]),
    ]

    def test_columns_equal_cli_csv_bit_for_bit(self):
        for kw, flags in self.CASES:
            with self.subTest(**kw):
                got = roughgas.sweep(**kw)
                want = csv_table(cli("sweep", *flags)[0])
                self.assertEqual(list(got), list(want))
                for name in want:
                    assert_column_equal(self, name, want[name], got[name])

    def test_dtypes_and_shapes(self):
        r = roughgas.sweep(vary="alpha", start=0.5, stop=1.0, points=257)
        self.assertEqual(list(r), ["alpha", "mass_ratio", "size_ratio", "theta", "zeta", "tau_tr", "tau_rot", "status"])
        for name, a in r.items():
            self.assertIsInstance(a, np.ndarray, name)
            self.assertEqual(a.shape, (257,), name)
            self.assertEqual(a.dtype.kind, "U" if name == "status" else "f", name)
            if name != "status":
                self.assertEqual(a.dtype, np.float64)
        s = roughgas.sweep(vary="alpha", start=0.5, stop=1.0, points=11, theory="sonine")
        for name in ["status", "host_status", "trust"]:
            self.assertEqual(s[name].dtype.kind, "U", name)

    def test_rotation_decoupled_points_have_nan_tau_rot(self):
        r = roughgas.sweep(vary="beta12", start=-1.0, stop=-0.5, points=3)
        self.assertEqual(r["status"][0], "rotation_decoupled")
        self.assertTrue(math.isnan(r["tau_rot"][0]))
        self.assertFalse(math.isnan(r["tau_tr"][0]))

    def test_bad_ranges_name_the_keyword(self):
        with self.assertRaises(ValueError) as c:
            roughgas.sweep(vary="size_ratio", start=-1.0, stop=2.0)
        self.assertIn("start", str(c.exception))
        _, err, status = cli("sweep", "--vary", "size-ratio", "--from", "-1", "--to", "2", check=False)
        self.assertEqual(status, 2)
        self.assertIn(str(c.exception), keyword_spelling(err))
        with self.assertRaises(ValueError) as c:
            roughgas.sweep(vary="alpha", start=0.5, stop=1.0, points=0)
        self.assertIn("points", str(c.exception))
        with self.assertRaises(ValueError) as c:
            roughgas.sweep(vary="alpha", start=0.5, stop=1.0, alpha=0.3)
        self.assertIn("alpha", str(c.exception))
        with self.assertRaises(TypeError):
            roughgas.sweep(vary="alpha", start=0.5, stop=1.0, out="x.csv")

    def test_keyboard_interrupt_keeps_the_points_done(self):
        # SIGINT from a timer thread while a long sweep runs (a Maxwellian tracer row costs
        # ~0.5 us of CPU, impurity-hcs.md eq. 8.13: 4e6 points take ~1 s on 2 threads, several
        # times the 0.15 s before the signal); the sweep stops between chunks of 2^17 points
        # (TRACER_CHUNK, src/python/sweep.rs), and the partial dict holds the complete rows
        # done (none if the signal came before the first chunk)
        total = 4_000_000
        timer = threading.Timer(0.15, os.kill, (os.getpid(), signal.SIGINT))
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt) as c:
                roughgas.sweep(vary="alpha", start=0.5, stop=1.0, points=total)
        finally:
            timer.cancel()
        part = c.exception.partial
        n = part["alpha"].shape[0]
        self.assertLess(n, total)
        self.assertEqual(n % 131072, 0)
        self.assertEqual(list(part), ["alpha", "mass_ratio", "size_ratio", "theta", "zeta", "tau_tr", "tau_rot", "status"])
        for name, a in part.items():
            self.assertEqual(a.shape, (n,), name)
        # the rows kept are the theory at their alpha (the host's and impurity's HCS of hcs()):
        # the host bit for bit; tau_tr of a continued row within eq. 8.8 of
        # derivations/impurity-hcs.md §8, 16 eps kappa + 2 eps, with kappa <= 20 over alpha in
        # [0, 1] at the seed scene (tests/sweepfast_agreement.rs): 7.5e-14, so 1e-13
        for k in range(0, n, max(1, n // 7)):
            d = roughgas.hcs(alpha=float(part["alpha"][k]))
            self.assertLessEqual(abs(part["tau_tr"][k] / d["impurity"]["tau_tr"] - 1), 1e-13)
            self.assertEqual(part["theta"][k], d["host"]["theta"])


class IndependentTheoryTest(unittest.TestCase):
    """roughgas.sweep against benches/sweep_numpy_reference.py: the tracer's Maxwellian theory
    written afresh with numpy from the derivations (host quadratic, impurity quartic by
    companion-matrix eigenvalues, stability by the 2x2 Jacobian), not from the crate's code."""

    def test_equal_density_sweep_agrees_with_the_numpy_theory(self):
        import importlib.util

        spec = importlib.util.spec_from_file_location(
            "sweep_numpy_reference", os.path.join(ROOT, "benches", "sweep_numpy_reference.py"))
        ref_mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(ref_mod)
        for alpha, beta, kappa in [(0.9, -0.5, 0.4), (0.7, -0.5, 0.4), (0.8, 0.3, 0.25)]:
            with self.subTest(alpha=alpha, beta=beta, kappa=kappa):
                got = roughgas.sweep(vary="size_ratio", start=0.5, stop=2.5, points=2001,
                                     mass_law="equal_density", alpha=alpha, beta=beta, kappa=kappa)
                ref = ref_mod.sweep_equal_density(0.5, 2.5, 2001, alpha, beta, kappa)
                for k in ["theta", "zeta", "tau_tr", "tau_rot"]:
                    # where the HCS exists must agree, then the values: the crate polishes its
                    # roots on the balance equations, numpy's eigenvalues of the companion
                    # matrix are good to ~1e-12 relative (measured max 9e-12 over 1e6 points);
                    # 1e-9 leaves room for the conditioning of the quartic near its corners
                    # and fails any error of 2 % (checked by scaling ref by 1.02: fails)
                    np.testing.assert_array_equal(np.isnan(got[k]), np.isnan(ref[k]), k)
                    np.testing.assert_allclose(got[k], ref[k], rtol=1e-9, equal_nan=True, err_msg=k)
                self.assertTrue((got["status"] == "hcs").sum() > 1000)


class DsmcTest(unittest.TestCase):
    SMALL = {"hosts": 500, "impurities": 200, "collisions_per_particle": 20, "replicas": 2, "quiet": True}
    FLAGS = ["--hosts", "500", "--impurities", "200", "--collisions-per-particle", "20", "--replicas", "2", "--quiet"]

    def test_report_equals_cli_json(self):
        for extra_kw, extra in [
            ({}, []),
            ({"size_ratio": 2.0, "mass_law": "equal_density", "initial": "theory"},
             ["--size-ratio", "2", "--mass-law", "equal-density", "--initial", "theory"]),
            ({"initial": (1.0, 2.0, 0.5), "seed": 7}, ["--initial", "1,2,0.5", "--seed", "7"]),
        ]:
            with self.subTest(**extra_kw):
                got = roughgas.dsmc(**self.SMALL, **extra_kw)
                want = cli_json("dsmc", *self.FLAGS, *extra, "--json")
                series = got.pop("series")
                self.assertEqual(without_timings(got), without_timings(want))
                self.assertEqual(series["time"].dtype, np.float64)

    def test_series_equals_cli_series_csv(self):
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"roughgas_py_series_{os.getpid()}.csv")
        cli("dsmc", *self.FLAGS, "--series", path)
        with open(path) as f:
            want = csv_table(f.read())
        os.remove(path)
        got = roughgas.dsmc(**self.SMALL)["series"]
        self.assertEqual(list(got), list(want))
        for name in want:
            assert_column_equal(self, name, want[name], got[name])

    def test_until_stationary_and_mixture_as_the_cli(self):
        got = roughgas.dsmc(hosts=500, collisions_per_particle=200, replicas=2, quiet=True,
                            until_stationary=True, target_stderr=0.05)
        want = cli_json("dsmc", "--hosts", "500", "--collisions-per-particle", "200", "--replicas", "2",
                        "--quiet", "--until-stationary", "--target-stderr", "0.05", "--json")
        got.pop("series")
        self.assertEqual(without_timings(got), without_timings(want))
        got = roughgas.dsmc(concentration=0.2, particles=1000, collisions_per_particle=10, replicas=2, quiet=True)
        want = cli_json("dsmc", "--concentration", "0.2", "--particles", "1000", "--collisions-per-particle", "10",
                        "--replicas", "2", "--quiet", "--json")
        got.pop("series")
        self.assertEqual(without_timings(got), without_timings(want))

    def test_several_tracer_species(self):
        got = roughgas.dsmc(**self.SMALL, size_ratios=[0.5, 2.0])
        want = cli_json("dsmc", *self.FLAGS, "--size-ratios", "0.5,2", "--json")
        self.assertNotIn("series", got)
        self.assertEqual(without_timings(got), without_timings(want))

    def test_bad_settings_raise_the_cli_message(self):
        for kw, flags in [({"hosts": 10}, ["--hosts", "10"]), ({"replicas": 0}, ["--replicas", "0"]),
                          ({"target_stderr": 2.0}, ["--target-stderr", "2"])]:
            with self.subTest(**kw):
                _, err, status = cli("dsmc", *flags, "--quiet", check=False)
                self.assertEqual(status, 2)
                with self.assertRaises(ValueError) as c:
                    roughgas.dsmc(quiet=True, **kw)
                self.assertIn(str(c.exception), keyword_spelling(err))
                self.assertIn(next(iter(kw)), str(c.exception))
        with self.assertRaises(ValueError):
            roughgas.dsmc(hosts=1.5)

    def test_keyboard_interrupt_returns_the_partial_report(self):
        # a run of about a minute, interrupted after 1 s: the CLI prints the report so far
        # ("interrupted": true) and exits 3; here KeyboardInterrupt carries that report
        timer = threading.Timer(1.0, os.kill, (os.getpid(), signal.SIGINT))
        t0 = time.monotonic()
        timer.start()
        try:
            with self.assertRaises(KeyboardInterrupt) as c:
                roughgas.dsmc(hosts=20000, impurities=2000, collisions_per_particle=1e5, replicas=2, quiet=True)
        finally:
            timer.cancel()
        self.assertLess(time.monotonic() - t0, 30.0)
        part = c.exception.partial
        self.assertIs(part["interrupted"], True)
        self.assertLess(part["collisions_per_particle"], 1e5)
        self.assertIn("time", part["series"])
        # the library's flag is cleared: the next run is not interrupted
        again = roughgas.dsmc(**self.SMALL)
        self.assertIs(again["interrupted"], False)


    def test_smooth_host_with_rough_tracers_is_refused(self):
        # no HCS (theta and the tracers grow without bound): the CLI's exit 2, here ValueError
        for run in (roughgas.dsmc, roughgas.md):
            with self.subTest(run=run.__name__):
                with self.assertRaises(ValueError) as c:
                    run(beta22=-1, hosts=200, impurities=20, collisions_per_particle=5, quiet=True)
                self.assertIn("beta22", str(c.exception))
                self.assertIn("without bound", str(c.exception))


class MdTest(unittest.TestCase):
    SMALL = {"hosts": 200, "impurities": 4, "collisions_per_particle": 10, "quiet": True}
    FLAGS = ["--hosts", "200", "--impurities", "4", "--collisions-per-particle", "10", "--quiet"]

    def test_report_and_series_equal_the_cli(self):
        got = roughgas.md(**self.SMALL)
        want = cli_json("md", *self.FLAGS, "--json")
        series = got.pop("series")
        self.assertEqual(without_timings(got), without_timings(want))
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"roughgas_py_md_{os.getpid()}.csv")
        cli("md", *self.FLAGS, "--series", path)
        with open(path) as f:
            table = csv_table(f.read())
        os.remove(path)
        self.assertEqual(list(series), list(table))
        for name in table:
            if name != "elapsed":  # wall seconds at each sample
                assert_column_equal(self, name, table[name], series[name])

    def test_bad_input(self):
        with self.assertRaises(ValueError) as c:
            roughgas.md(packing=0.9, quiet=True)
        self.assertIn("packing", str(c.exception))
        with self.assertRaises(ValueError) as c:
            roughgas.md(zero_density=0.03, quiet=True)  # above packing 0.02
        self.assertIn("zero_density", str(c.exception))
        self.assertIn("(0, packing = 0.02)", str(c.exception))

    def test_zero_density_equals_the_cli_and_eq_9_7(self):
        # session 23: md(zero_density=...) was refused ("the CLI's only"); now the CLI's pair of
        # runs and its document. The extrapolation is eq. 9.7's line through the two runs:
        # x0 = (phi_a x_b - phi_b x_a) / (phi_a - phi_b), its error the same weights' sum in
        # quadrature; both checked on the numbers the module returns
        kw = {"hosts": 300, "impurities": 30, "collisions_per_particle": 20, "quiet": True}
        got = roughgas.md(zero_density=0.005, **kw)
        want = cli_json(
            "md", "--hosts", "300", "--impurities", "30", "--collisions-per-particle", "20",
            "--quiet", "--zero-density", "0.005", "--json",
        )
        self.assertNotIn("series", got)
        self.assertEqual(without_timings(got), without_timings(want))
        z = got["zero_density"]
        self.assertEqual(z["packings"], [0.02, 0.005])
        a, b = got["runs"]
        self.assertEqual((a["packing"], b["packing"]), (0.02, 0.005))
        pa, pb = 0.02, 0.005
        for q in ("theta", "tau_tr", "tau_rot"):
            xa, xb = a[q]["mean"], b[q]["mean"]
            line = (pa * xb - pb * xa) / (pa - pb)
            self.assertAlmostEqual(z[q]["mean"], line, delta=1e-12 * abs(line), msg=q)
            se = math.hypot(pa * b[q]["stderr"], pb * a[q]["stderr"]) / (pa - pb)
            self.assertAlmostEqual(z[q]["stderr"], se, delta=1e-9 * se, msg=q)

    def test_replicas_until_stationary_equal_the_cli(self):
        # newuser21: md(replicas=2) raised ValueError "replicas above 1 does not take
        # checkpoint, resume or series" (the module always asked for the series); now the
        # CLI's --json document, without "series" (one series needs one trajectory)
        base = {"hosts": 300, "impurities": 30, "replicas": 2, "quiet": True}
        for extra_kw in [
            {"collisions_per_particle": 20},
            {"collisions_per_particle": 3000, "until_stationary": True, "target_stderr": 0.05, "seed": 4},
        ]:
            with self.subTest(**extra_kw):
                kw = {**base, **extra_kw}
                flags = []
                for k, v in kw.items():
                    flag = "--" + k.replace("_", "-")
                    flags += [flag] if v is True else [flag, str(v)]
                got = roughgas.md(**kw)
                want = cli_json("md", *flags, "--json")
                self.assertNotIn("series", got)
                self.assertEqual(got["replicas"], 2)
                self.assertEqual(without_timings(got), without_timings(want))
        self.assertEqual(got["stopped"], "stationary")

    def test_distributions_of_disks_are_refused_as_the_cli_refuses_them(self):
        # newuser20: md(dimension=2, distributions=True) compared disks with the spheres'
        # Maxwellian references; refused now (the CLI too, exit 2), as dsmc refuses it
        for fn in (roughgas.md, roughgas.dsmc):
            with self.subTest(fn=fn.__name__):
                with self.assertRaises(ValueError) as c:
                    fn(dimension=2, distributions=True, **self.SMALL)
                self.assertIn("distributions", str(c.exception))
                self.assertIn("dimension 2", str(c.exception))


class MimicAndSceneTest(unittest.TestCase):
    def test_mimic_equals_cli(self):
        self.assertEqual(roughgas.mimic(size_ratio=2.0), cli_json("mimic", "--json", "--size-ratio", "2"))
        self.assertEqual(roughgas.mimic(size_ratio=1.5, concentration=0.2),
                         cli_json("mimic", "--json", "--size-ratio", "1.5", "--concentration", "0.2"))
        got = roughgas.mimic(start=0.5, stop=3.0, points=11)
        want = csv_table(cli("mimic", "--from", "0.5", "--to", "3", "--points", "11")[0])
        self.assertEqual(list(got), list(want))
        for name in want:
            assert_column_equal(self, name, want[name], got[name])
        with self.assertRaises(ValueError) as c:
            roughgas.mimic(mass_ratio=2.0)
        self.assertIn("mass_ratio", str(c.exception))

    def test_scene_file_and_dict(self):
        path = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"roughgas_py_scene_{os.getpid()}.toml")
        with open(path, "w") as f:
            f.write("[physics]\nalpha = 0.8\nsize_ratio = 1.5\nmass_ratio = 2.0\n")
        try:
            want = cli_json("hcs", "--json", "--scene", path)
            self.assertEqual(roughgas.hcs(scene=path), want)
            scene = roughgas.load_scene(path)
            self.assertEqual(scene["physics"]["alpha22"], 0.8)
            self.assertEqual(roughgas.hcs(scene=scene)["impurity"], want["impurity"])
            # keywords win over the scene, as flags do
            self.assertEqual(roughgas.hcs(scene=path, alpha12=0.5),
                             cli_json("hcs", "--json", "--scene", path, "--alpha12", "0.5"))
        finally:
            os.remove(path)
        with self.assertRaises(ValueError) as c:
            roughgas.hcs(scene={"physics": {"alpha22": 7.0}})
        # the key of the dict is named; not the temporary file the dict was written to (the
        # message began `/tmp/roughgas-scene-PID-N.toml: invalid value 7 ...`)
        self.assertIn("`physics.alpha22`", str(c.exception))
        self.assertTrue(str(c.exception).startswith("scene (dict): "), str(c.exception))
        self.assertNotIn("roughgas-scene-", str(c.exception))


class DimensionTest(unittest.TestCase):
    def test_dimension_is_passed_to_the_cli_code(self):
        # dimension=3 is the default; 2 (disks) is refused, or computed, exactly as the CLI does
        self.assertEqual(roughgas.hcs(dimension=3), roughgas.hcs())
        for fn, cmd, kw in [
            (roughgas.hcs, ["hcs"], {}),
            (roughgas.sweep, ["sweep", "--vary", "alpha", "--from", "0.5", "--to", "1"],
             {"vary": "alpha", "start": 0.5, "stop": 1.0}),
            (roughgas.dsmc, ["dsmc", "--quiet", "--hosts", "500", "--collisions-per-particle", "5"],
             {"quiet": True, "hosts": 500, "collisions_per_particle": 5}),
            (roughgas.mimic, ["mimic"], {}),
        ]:
            for d in [2, 4]:
                with self.subTest(cmd=cmd[0], dimension=d):
                    out, err, status = cli(*cmd, "--dimension", str(d), *(["--json"] if cmd[0] in ("hcs", "mimic", "dsmc") else []), check=False)
                    if status == 0:  # the module is 2D-capable: the same numbers
                        got = fn(dimension=d, **kw)
                        if cmd[0] == "sweep":
                            want = csv_table(out)
                            for name in want:
                                assert_column_equal(self, name, want[name], got[name])
                        else:
                            got.pop("series", None)
                            self.assertEqual(without_timings(got), without_timings(json.loads(out)))
                        continue
                    self.assertEqual(status, 2)
                    with self.assertRaises(ValueError) as c:
                        fn(dimension=d, **kw)
                    self.assertIn(str(c.exception), keyword_spelling(err))
                    self.assertIn("dimension", str(c.exception))


class DocumentationTest(unittest.TestCase):
    def test_every_function_has_a_docstring(self):
        for name in roughgas.__all__:
            if name.startswith("__"):
                continue
            doc = getattr(roughgas, name).__doc__ or ""
            self.assertGreater(len(doc), 200, name)
        self.assertIn("status", roughgas.sweep.__doc__)

    def test_kappa_range_names_the_disks_range_too(self):
        # it said only "in (0, 2/3]", which refuses nothing of dimension=2's (0, 1]
        self.assertIn("(0, 2/3] (disks: (0, 1])", roughgas.hcs.__doc__)
        roughgas.hcs(kappa1=0.8, dimension=2)
        with self.assertRaises(ValueError):
            roughgas.hcs(kappa1=0.8)

    def test_stubs_ship_with_the_package(self):
        pkg = os.path.dirname(roughgas.__file__)
        self.assertTrue(os.path.exists(os.path.join(pkg, "py.typed")))
        with open(os.path.join(pkg, "__init__.pyi")) as f:
            stubs = f.read()
        for name in ["hcs", "sweep", "dsmc", "md", "mimic", "load_scene"]:
            self.assertIn(f"def {name}(", stubs)


if __name__ == "__main__":
    unittest.main()
