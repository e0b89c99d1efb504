#!/usr/bin/env python3
"""Check that roughgas's modules import downward only and form no cycle.

Reads every src/**/*.rs, strips comments and string literals, and collects the module paths
each file names (`use crate::..`, `use super::..`, `use self::..`, `use child::..`, inline
`crate::a::b::f()` / `super::x::y` paths, nested `use a::{b, c::{d}}` groups). Each path is
resolved to the deepest module that exists, following re-exports (`pub use x::Y` in a
mod.rs, and private `use` lines a child reaches with `super::Y`) to the module that defines
the item, giving edges between modules. Code inside inline `#[cfg(test)] mod ... { }`
blocks and in test-only files (`#[cfg(test)] mod name;`) is left out unless `--tests` is
given: tests may look sideways (e.g. dsmc::classes's tests drive dsmc::kernel).
`--edges` prints every edge found. A module (or util) that is new at the top level must be
added to LAYERS, else the script reports it as an upward import.

Checks:
 1. the top-level layering stated in src/lib.rs (LAYERS below must match it): every import
    goes to a strictly lower layer;
 2. no cycle between top-level modules;
 3. no cycle between the submodules of md/, dsmc/, observe/, theory/, figures/ and cli/ (and
    their children, e.g. md::engine's parts), collapsed to the first level below the folder.
    KNOWN_CYCLES lists cycles that are known and being fixed (now none): each is reported as
    KNOWN and not counted as a problem while it exists, and reported as STALE (a problem) once
    it is gone, so an exception is removed when its fix merges. `--strict` counts known
    cycles too.

Exit status 0 when clean, 1 when a cycle or an upward import is found. Usage:
    python3 .ci/layers.py [--edges] [--tests] [--strict]
"""

import os
import re
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src")

# Layer of each top-level module (lower number = lower layer); an import must go to a strictly
# lower layer. Keep in sync with the module doc comment of src/lib.rs.
LAYERS = {
    "error": 0,
    "counters": 0,
    "interrupt": 0,
    "util": 0,
    "io": 1,
    "model": 1,
    "collision": 2,
    "observe": 3,
    "theory": 4,
    "dsmc": 5,
    "md": 5,
    "scene": 6,
    "provenance": 7,
    "hcs_report": 8,
    "figures": 9,
    "batch": 9,
    "cli": 10,
    "python": 11,
    "main": 11,
}
SUBTREES = ["md", "dsmc", "observe", "theory", "figures", "cli"]

# Cycles known and being fixed on another branch (subtree, sorted members): not counted unless
# --strict. Issue 21 item 16: cli/md.rs <-> cli/md_zero.rs, broken by the md helper; remove
# this entry when that fix is merged (the check then reports the entry as stale).
KNOWN_CYCLES = set()  # cli::md <-> cli::md_zero was broken (issue 21 item 16): none left

KEYWORDS = {"crate", "super", "self", "std", "core", "alloc"}


def strip(src):
    """Remove comments, string and char literals (keep newlines and lifetimes)."""
    out = []
    i, n = 0, len(src)
    while i < n:
        c = src[i]
        if src.startswith("//", i):
            j = src.find("\n", i)
            i = n if j < 0 else j
        elif src.startswith("/*", i):
            depth, i = 1, i + 2
            while i < n and depth:
                if src.startswith("/*", i):
                    depth, i = depth + 1, i + 2
                elif src.startswith("*/", i):
                    depth, i = depth - 1, i + 2
                else:
                    i += 1
        elif c == "r" and re.match(r'r#*"', src[i:i + 10]) and (i == 0 or not (src[i - 1].isalnum() or src[i - 1] == "_")):
            m = re.match(r'r(#*)"', src[i:])
            end = '"' + m.group(1)
            j = src.find(end, i + len(m.group(0)))
            i = n if j < 0 else j + len(end)
            out.append('""')
        elif c == '"':
            i += 1
            while i < n and src[i] != '"':
                i += 2 if src[i] == "\\" else 1
            i += 1
            out.append('""')
        elif c == "'":
            m = re.match(r"'(\\.[^']*|[^\\'])'", src[i:])
            if m:
                i += len(m.group(0))
                out.append("' '")
            else:  # a lifetime
                out.append(c)
                i += 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def module_of(path):
    rel = os.path.relpath(path, ROOT)[:-3].split(os.sep)
    if rel == ["lib"]:
        return []
    if rel == ["main"]:
        return ["main"]
    if rel[-1] == "mod":
        rel = rel[:-1]
    return rel


def collect_modules():
    mods = {}
    for dirpath, _, files in os.walk(ROOT):
        for f in files:
            if f.endswith(".rs"):
                p = os.path.join(dirpath, f)
                mods[tuple(module_of(p))] = p
    return mods


TOKEN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*|::|\{|\}|,|;|\*|#\[[^\]]*\]|.", re.S)


def tokens(code):
    return [t for t in TOKEN.findall(code) if not t.isspace()]


def parse_use_tree(toks, i, prefix, out, names=None):
    """Parse a use tree starting at toks[i]; append full paths to out (and the names they
    bind to names, None for a glob); return the next index."""
    if names is None:
        names = []
    path = list(prefix)
    while i < len(toks):
        t = toks[i]
        if t == "{":
            i += 1
            while toks[i] != "}":
                i = parse_use_tree(toks, i, path, out, names)
                if toks[i] == ",":
                    i += 1
            return i + 1
        if t == "*":
            out.append(path)
            names.append(None)
            return i + 1
        if re.match(r"[A-Za-z_]", t):
            path.append(t)
            i += 1
            if i < len(toks) and toks[i] == "::":
                i += 1
                continue
            name = path[-1]
            if i < len(toks) and toks[i] == "as":
                name = toks[i + 1]
                i += 2
            if name == "self":
                path = path[:-1]
                name = path[-1] if path else None
            out.append(path)
            names.append(name)
            return i
        return i + 1
    return i


def top_level_uses(toks):
    """name -> path of every `use` at the top level of a file (not inside braces)."""
    out, depth, i = {}, 0, 0
    while i < len(toks):
        t = toks[i]
        if t == "{":
            depth += 1
        elif t == "}":
            depth -= 1
        elif t == "use" and depth == 0:
            paths, names = [], []
            j = parse_use_tree(toks, i + 1, [], paths, names)
            for path, name in zip(paths, names):
                if name:
                    out[name] = path
            i = j
            continue
        i += 1
    return out


IMPORTS = {}


def analyse(mods):
    for key, p in mods.items():
        IMPORTS[key] = top_level_uses(tokens(strip(open(p).read())))
    test_files = set()
    for key, p in mods.items():
        code = strip(open(p).read())
        for m in re.finditer(r"#\[cfg\(test\)\]\s*(?:pub(?:\([a-z]+\))?\s+)?mod\s+(\w+)\s*;", code):
            test_files.add(key + (m.group(1),))
    edges = {}  # (from, to) -> set of (file, kind)
    for key, p in mods.items():
        code = strip(open(p).read())
        toks = tokens(code)
        # track inline modules: stack of (name, depth, is_test)
        stack = []
        depth = 0
        pending_mod = None
        cfg_test = False
        i = 0
        file_is_test = key in test_files or any(key[:k] in test_files for k in range(1, len(key)))
        while i < len(toks):
            t = toks[i]
            if t.startswith("#[cfg(test"):
                cfg_test = True
                i += 1
                continue
            if t == "mod" and i + 2 < len(toks) and toks[i + 2] == "{":
                pending_mod = (toks[i + 1], cfg_test or toks[i + 1] == "tests")
                i += 2
                continue
            if t == "{":
                depth += 1
                if pending_mod:
                    stack.append((pending_mod[0], depth, pending_mod[1]))
                    pending_mod = None
                cfg_test = False
                i += 1
                continue
            if t == "}":
                if stack and stack[-1][1] == depth:
                    stack.pop()
                depth -= 1
                i += 1
                continue
            if t == ";":
                cfg_test = False
            here = list(key) + [s[0] for s in stack]
            in_test = file_is_test or any(s[2] for s in stack)
            paths = []
            if t == "use":
                j = parse_use_tree(toks, i + 1, [], paths)
                i = j
                cfg_test = False
            elif t in ("crate", "super", "roughgas") and i + 1 < len(toks) and toks[i + 1] == "::":
                p_ = [t]
                j = i + 1
                while j + 1 < len(toks) and toks[j] == "::" and re.match(r"[A-Za-z_]", toks[j + 1]):
                    p_.append(toks[j + 1])
                    j += 2
                if j < len(toks) and toks[j] == "::" and j + 1 < len(toks) and toks[j + 1] == "{":
                    parse_use_tree(toks, j + 1, p_, paths)
                else:
                    paths.append(p_)
                i = j
            else:
                i += 1
                continue
            for path in paths:
                target = resolve(here, path, mods, key == ("main",))
                if target is None:
                    continue
                src_mod = tuple(key)
                if target == src_mod or src_mod[: len(target)] == target and target:
                    # an import of an ancestor (e.g. `use super::Thing` from a child): an
                    # edge to the parent module's own file
                    pass
                edges.setdefault((src_mod, target), set()).add(
                    (os.path.relpath(p, os.path.join(ROOT, "..")), "test" if in_test else "code")
                )
    return edges


def resolve(here, path, mods, is_main, seen=()):
    if not path:
        return None
    base = list(here)
    segs = list(path)
    if segs[0] == "crate":
        base, segs = [], segs[1:]
    elif segs[0] == "roughgas":
        base, segs = [], segs[1:]
    elif segs[0] == "self":
        segs = segs[1:]
    elif segs[0] == "super":
        while segs and segs[0] == "super":
            base = base[:-1]
            segs = segs[1:]
    else:
        # a bare first segment: a child module of here, else external (std, crates)
        if tuple(base + [segs[0]]) not in mods or segs[0] in KEYWORDS:
            return None
    target = list(base)
    k = 0
    for s in segs:
        if tuple(target + [s]) in mods:
            target.append(s)
            k += 1
        else:
            break
    if is_main and not target:
        return None
    # follow a re-export / an import of the parent that the path names
    if k < len(segs):
        name = segs[k]
        imp = IMPORTS.get(tuple(target), {})
        if name in imp and (tuple(target), name) not in seen:
            via = resolve(list(target), imp[name], mods, False, seen + ((tuple(target), name),))
            if via is not None:
                return via
    return tuple(target)


def find_cycles(nodes, adj):
    """Tarjan's strongly connected components; return those with more than one node."""
    index, low, on, stack, out = {}, {}, set(), [], []
    counter = [0]

    def strong(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in adj.get(v, ()):
            if w not in index:
                strong(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            strong(v)
    return out


def main():
    show_edges = "--edges" in sys.argv
    include_tests = "--tests" in sys.argv
    strict = "--strict" in sys.argv
    seen_known = set()
    mods = collect_modules()
    edges = analyse(mods)
    problems = 0

    def kept(files):
        return [f for f in files if include_tests or f[1] == "code"]

    # 1 + 2: top level
    top = {}
    for (a, b), files in edges.items():
        fs = kept(files)
        if not fs or not a or not b:
            continue
        ta, tb = a[0], b[0]
        if ta == tb:
            continue
        top.setdefault((ta, tb), set()).update(f for f, _ in fs)
    for (ta, tb), files in sorted(top.items()):
        la, lb = LAYERS.get(ta), LAYERS.get(tb)
        bad = la is None or lb is None or lb >= la
        if show_edges or bad:
            print(("UPWARD  " if bad else "        ") + f"{ta} -> {tb}: {', '.join(sorted(files))}")
        problems += bad
    adj = {}
    for ta, tb in top:
        adj.setdefault(ta, set()).add(tb)
    for comp in find_cycles(set(adj) | {b for s in adj.values() for b in s}, adj):
        print("CYCLE (top level): " + " <-> ".join(comp))
        problems += 1
    # 3: inside subtrees
    for sub in SUBTREES:
        adj, why = {}, {}
        for (a, b), files in edges.items():
            fs = kept(files)
            if not fs or len(a) < 2 or len(b) < 2 or a[0] != sub or b[0] != sub:
                continue
            na, nb = a[1], b[1]
            if na == nb:
                continue
            adj.setdefault(na, set()).add(nb)
            why.setdefault((na, nb), set()).update(f for f, _ in fs)
            if show_edges:
                print(f"        {sub}::{na} -> {sub}::{nb}: {', '.join(sorted(f for f, _ in fs))}")
        for comp in find_cycles(set(adj) | {b for s in adj.values() for b in s}, adj):
            known = (sub, tuple(comp)) in KNOWN_CYCLES and not strict
            if known:
                seen_known.add((sub, tuple(comp)))
            print(("KNOWN " if known else "") + f"CYCLE ({sub}/): " + " <-> ".join(comp))
            for x in comp:
                for y in comp:
                    if (x, y) in why:
                        print(f"    {x} -> {y}: {', '.join(sorted(why[(x, y)]))}")
            problems += not known
        # second level, e.g. md::engine's parts
        adj2 = {}
        for (a, b), files in edges.items():
            fs = kept(files)
            if not fs or len(a) < 3 or len(b) < 3 or a[:2] != b[:2] or a[0] != sub:
                continue
            if a[2] != b[2]:
                adj2.setdefault(a[:3], set()).add(b[:3])
        for comp in find_cycles(set(adj2) | {b for s in adj2.values() for b in s}, adj2):
            print(f"CYCLE ({sub} second level): " + " <-> ".join("::".join(c) for c in comp))
            problems += 1
    for sub, comp in sorted(KNOWN_CYCLES - seen_known):
        if not strict:
            print(f"STALE known cycle ({sub}/): {' <-> '.join(comp)} is gone: remove it from KNOWN_CYCLES")
            problems += 1
    if problems:
        print(f"{problems} problem(s)")
        return 1
    print("layers: clean (downward imports only, no cycles)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
