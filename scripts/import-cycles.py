#!/usr/bin/env python3
"""Finds import cycles between a crate's modules from its `use` lines and
the `crate::` / `super::` paths its code names.

    scripts/import-cycles.py            (from the repository root)

Each `.rs` file under a crate's `src/` is one module (`a.rs` and `a/mod.rs`
are `a`; `lib.rs` and `main.rs` the root; a file named by a
`#[path = "…"] mod name;` declaration is the declaring module's `name`). A `use` line (`use crate::…`,
`use super::…`, `use self::…`, braces expanded) or a path in code
(`crate::a::f()`, outside comments) names the deepest module it reaches;
`#[cfg(test)]` code counts as its file's. An edge A → B is kept
when neither module contains the other: a module using its own parent or
child is how Rust splits a file, not a cycle. A cycle is a strongly
connected component of two or more modules; each is printed with the edges
inside it. Exit status: 0 without cycles, 1 with (the count is printed).
"""

import os
import re
import sys

CRATES = ["renderer", "app", "tests"]


def module_of(root, path):
    rel = os.path.relpath(path, root)[: -len(".rs")].split(os.sep)
    if rel[-1] in ("mod", "lib", "main"):
        rel = rel[:-1]
    return tuple(rel)


def module_paths(text):
    """The paths of every `use` statement (braces expanded), then every
    other `crate::` / `super::` path written in code (comments and doc
    comments stripped)."""
    text = re.sub(r"//[^\n]*", "", text)
    for match in re.finditer(r"\buse\s+([^;]+);", text):
        yield from expand(match.group(1).replace("\n", " ").strip())
    for match in re.finditer(r"\b(?:crate|super)(?:::\w+)+", text):
        yield match.group(0).split("::")


def expand(tree):
    tree = tree.strip()
    brace = tree.find("{")
    if brace < 0:
        yield [part.strip() for part in tree.split(" as ")[0].split("::") if part.strip()]
        return
    prefix = [part for part in tree[:brace].split("::") if part.strip()]
    inner = tree[brace + 1 : tree.rfind("}")]
    depth, start = 0, 0
    for i, c in enumerate(inner + ","):
        if c == "{":
            depth += 1
        elif c == "}":
            depth -= 1
        elif c == "," and depth == 0:
            item = inner[start:i].strip()
            start = i + 1
            if item:
                for rest in expand(item):
                    yield [p.strip() for p in prefix] + rest


def resolve(module, path, modules):
    """The deepest known module `path` (used from `module`) reaches."""
    if not path:
        return None
    if path[0] == "crate":
        base, rest = (), path[1:]
    elif path[0] == "super":
        base, rest = module, path
        while rest and rest[0] == "super":
            base, rest = base[:-1], rest[1:]
    elif path[0] == "self":
        base, rest = module, path[1:]
    else:
        return None
    target = tuple(base)
    for part in rest:
        if target + (part,) in modules:
            target = target + (part,)
        else:
            break
    return target


def contains(a, b):
    return b[: len(a)] == a


def cycles_of(edges, nodes):
    """Strongly connected components (Tarjan) of two or more nodes."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(edges.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    sys.setrecursionlimit(10000)
    for v in sorted(nodes):
        if v not in index:
            visit(v)
    return found


def name(crate, module):
    return crate + "::" + ("::".join(module) if module else "(root)")


def main():
    total = 0
    for crate in CRATES:
        root = os.path.join(crate, "src")
        if not os.path.isdir(root):
            continue
        files = {}
        for folder, _, names in os.walk(root):
            for file_name in names:
                if file_name.endswith(".rs"):
                    path = os.path.join(folder, file_name)
                    files[module_of(root, path)] = path
        # A `#[path = "…"] mod name;` declaration puts its file at the
        # declaring module's `name`, wherever the file lies (the tests of a
        # file, in its folder's `tests/`).
        for module, path in list(files.items()):
            with open(path, encoding="utf-8") as source:
                text = source.read()
            for match in re.finditer(
                r'#\[path\s*=\s*"([^"]+)"\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*;', text
            ):
                target = os.path.normpath(os.path.join(os.path.dirname(path), match.group(1)))
                for other, other_path in list(files.items()):
                    if os.path.normpath(other_path) == target:
                        del files[other]
                        files[module + (match.group(2),)] = other_path
        modules = set(files)
        edges = {}
        for module, path in files.items():
            with open(path, encoding="utf-8") as source:
                text = source.read()
            for use in module_paths(text):
                target = resolve(module, use, modules)
                if target is None or contains(module, target) or contains(target, module):
                    continue
                edges.setdefault(module, set()).add(target)
        for component in cycles_of(edges, modules):
            total += 1
            inside = set(component)
            print(f"cycle {total}: " + ", ".join(name(crate, m) for m in component))
            for a in component:
                for b in sorted(edges.get(a, ())):
                    if b in inside:
                        print(f"    {name(crate, a)} -> {name(crate, b)}")
    print(f"{total} import cycles")
    return 1 if total else 0


if __name__ == "__main__":
    sys.exit(main())
