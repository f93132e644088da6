#!/usr/bin/env python3
"""Fails when the modules of a workspace crate import each other in a circle.

For each crate under crates/, every top-level module (src/NAME.rs or src/NAME/mod.rs;
a module's own submodules count as the module) is a node, and `crate::NAME` in its code
(comments and doc links left out, `use crate::{a, b}` groups included) an edge. A strongly
connected set of two or more modules is a circle: printed, exit 1.

Run: python3 scripts/check_import_cycles.py [--self-test]   (CI runs both)
"""
import pathlib
import re
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent


def code_of(path):
    """The file's text without comments (line comments, doc comments, block comments)."""
    text = path.read_text()
    text = re.sub(r"/\*.*?\*/", "", text, flags=re.S)
    return "\n".join(line.split("//", 1)[0] for line in text.splitlines())


def targets(code):
    """Module names reached through `crate::` paths, groups expanded."""
    out = set(re.findall(r"\bcrate::([a-z_][a-z0-9_]*)", code))
    for group in re.findall(r"\bcrate::\{([^}]*)\}", code, flags=re.S):
        out.update(re.findall(r"(?:^|,)\s*([a-z_][a-z0-9_]*)", group))
    return out


def modules(src):
    """Top-level module name -> its files."""
    mods = {}
    for f in sorted(src.rglob("*.rs")):
        rel = f.relative_to(src).parts
        if rel in (("lib.rs",), ("main.rs",)):
            continue
        name = rel[0][:-3] if len(rel) == 1 else rel[0]
        mods.setdefault(name, []).append(f)
    return mods


def circles(graph):
    """Strongly connected sets of two or more nodes (Tarjan)."""
    index, low, stack, on, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def check(root):
    """Prints each circle of the crates under `root`; returns how many."""
    bad = 0
    for src in sorted(root.glob("crates/*/src")):
        mods = modules(src)
        graph = {
            m: {t for f in files for t in targets(code_of(f)) if t in mods and t != m}
            for m, files in mods.items()
        }
        for part in circles(graph):
            bad += 1
            edges = [f"{a} -> {b}" for a in part for b in sorted(graph[a]) if b in part]
            print(f"{src.parent.name}: modules {', '.join(part)} import each other: "
                  + "; ".join(edges))
    return bad


def self_test():
    """A circle through a `use crate::{..}` group and a submodule is found; references in
    comments and doc links are not edges."""
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        src = pathlib.Path(tmp, "crates", "x", "src")
        (src / "c").mkdir(parents=True)
        (src / "lib.rs").write_text("mod a; mod b; mod c;\n")
        (src / "a.rs").write_text("use crate::{error, b::Thing};\n")
        (src / "c" / "mod.rs").write_text("mod inner;\n")
        (src / "c" / "inner.rs").write_text("use crate::a::X;\n")
        (src / "b.rs").write_text("use crate::c::Y; // crate::a in a comment\n")
        assert check(pathlib.Path(tmp)) == 1, "the circle a -> b -> c -> a was missed"
        (src / "c" / "inner.rs").write_text("/// [`crate::a::X`]\n/* crate::a */\n")
        assert check(pathlib.Path(tmp)) == 0, "a comment counted as an import"
    print("self-test passed")


def main():
    if "--self-test" in sys.argv:
        self_test()
    if check(ROOT):
        sys.exit(1)
    print("no import circle in any crate")


if __name__ == "__main__":
    main()
