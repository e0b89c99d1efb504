#!/usr/bin/env python3
"""The Python call overhead of one `roughgas.hcs` point (issue 23: at most 20 microseconds).

Times, with timeit (the best of --rounds runs of 100 calls each, the cases interleaved;
microseconds per call):
  * roughgas.hcs() with the default scene and with a few keywords: the whole call
    (keywords to flags, the CLI's parser and checks, the theory, the document, the dict);
  * roughgas.sweep(points=1) of one point (the same parse and theory, a dict of arrays);
  * a Python function taking the same keywords and returning a small dict (the floor of any
    call from Python with keywords, for scale).
and, when the bench example is built (`cargo build --release --example hcs_document_cost`),
the Rust document of each hcs case alone (what the CLI's `hcs --json` builds before printing,
timed by that example in the same run, alternated with the Python calls): the overhead is the
call minus the document.

Usage: python3 benches/python_overhead.py [--rounds R] [--document-cost PATH]
"""

import argparse
import os
import subprocess
import timeit

import roughgas

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def floor_call(**kw):
    return {"host": {"theta": 1.0}, "impurity": dict(kw)}


CASES = {
    "hcs()": lambda: roughgas.hcs(),
    "hcs(size_ratio=2.0, mass_ratio=8.0, alpha=0.8)": lambda: roughgas.hcs(
        size_ratio=2.0, mass_ratio=8.0, alpha=0.8
    ),
    "sweep(vary='size_ratio', points=1)": lambda: roughgas.sweep(
        vary="size_ratio", start=2.0, stop=2.0, points=1
    ),
    "python function, same keywords (floor)": lambda: floor_call(
        size_ratio=2.0, mass_ratio=8.0, alpha=0.8
    ),
}


def document_costs(path, rounds):
    """{case: microseconds} from the bench example, or {} if it is not built."""
    if not os.path.exists(path):
        return {}
    out = subprocess.run([path, str(rounds)], capture_output=True, text=True, check=True).stdout
    costs = {}
    for line in out.splitlines():
        if line.startswith("document "):
            name, us = line[len("document "):].rsplit(" ", 1)
            costs[name] = float(us)
    return costs


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--rounds", type=int, default=90)
    ap.add_argument("--document-cost", default=os.path.join(ROOT, "target", "release", "examples", "hcs_document_cost"))
    a = ap.parse_args()
    best = {name: float("inf") for name in CASES}
    doc = {}
    # alternate: a third of the rounds, the Rust documents, again (the machine's load moves)
    # (many short runs, cases interleaved: on a loaded machine the best run is the cost)
    for f in CASES.values():
        f()  # warm up (the parser is built on the first call)
    for part in range(3):
        for _ in range(max(1, a.rounds // 3)):
            for name, f in CASES.items():
                t = timeit.timeit(f, number=100) / 100
                best[name] = min(best[name], t * 1e6)
        for name, us in document_costs(a.document_cost, max(1, a.rounds // 3)).items():
            doc[name] = min(doc.get(name, float("inf")), us)
    for name, us in best.items():
        line = f"{name:48s} {us:8.1f} us per call"
        if name in doc:
            line += f"   Rust document {doc[name]:6.1f} us   overhead {us - doc[name]:6.1f} us"
        print(line)
    if not doc:
        print(f"(no {a.document_cost}: build it to see the overhead without the document)")


if __name__ == "__main__":
    main()
