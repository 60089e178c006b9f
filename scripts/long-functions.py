#!/usr/bin/env python3
"""Lists the non-test Rust functions longer than a bound (default 80 lines).

    scripts/long-functions.py [LINES]     (from the repository root)

Reads every `.rs` file of the crates' `src/` folders. Test code is left
out: files named `tests.rs` or `*_tests.rs` or under a `tests/` folder, `#[cfg(test)]`
modules and `#[test]` functions. A function runs from its `fn` line to its
closing brace (comments, strings and character literals are blanked first,
so their braces do not count); a nested function is counted inside its
parent and on its own. Prints one line per function, longest first, then
the count. Exit status: 0 when none is over the bound, 1 otherwise.
"""

import os
import re
import sys

CRATES = ["renderer", "app", "tests"]


def blank(text):
    """`text` with comments, strings and char literals replaced by spaces
    (newlines kept, so line numbers stay)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith("//", i):
            j = text.find("\n", i)
            j = n if j < 0 else j
            out.append(" " * (j - i))
            i = j
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == "r" and re.match(r'r#*"', text[i:]) and not (i and (text[i - 1].isalnum() or text[i - 1] == "_")):
            hashes = re.match(r"r(#*)\"", text[i:]).group(1)
            end = '"' + hashes
            j = text.find(end, i + 2 + len(hashes))
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r"[^\n]", " ", text[i:j]))
            i = j
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(re.sub(r"[^\n]", " ", text[i : j + 1]))
            i = j + 1
        elif c == "'" and re.match(r"'(\\.|[^\\'\n])'", text[i:]):
            m = re.match(r"'(\\.|[^\\'\n])'", text[i:])
            out.append(" " * len(m.group(0)))
            i += len(m.group(0))
        else:
            out.append(c)
            i += 1
    return "".join(out)


def block_end(code, open_brace):
    depth = 0
    for j in range(open_brace, len(code)):
        if code[j] == "{":
            depth += 1
        elif code[j] == "}":
            depth -= 1
            if depth == 0:
                return j
    return len(code) - 1


def functions(code):
    """(name, first line, line count) of each non-test function."""
    skipped = []
    for m in re.finditer(r"#\[cfg\(test\)\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+\w+\s*\{", code):
        skipped.append((m.start(), block_end(code, m.end() - 1)))
    for m in re.finditer(r"\bfn\s+(\w+)[^;{]*\{", code):
        start = m.start()
        if any(a <= start <= b for a, b in skipped):
            continue
        before = code[max(0, start - 200) : start]
        if re.search(r"#\[test\]\s*(?:#\[[^\]]*\]\s*)*(?:pub\s+)?(?:async\s+)?$", before):
            continue
        end = block_end(code, m.end() - 1)
        first = code.count("\n", 0, start) + 1
        last = code.count("\n", 0, end) + 1
        yield m.group(1), first, last - first + 1


def main():
    bound = int(sys.argv[1]) if len(sys.argv) > 1 else 80
    found = []
    for crate in CRATES:
        root = os.path.join(crate, "src")
        for folder, _, names in os.walk(root):
            if "tests" in folder.split(os.sep):
                continue
            for file_name in names:
                if not file_name.endswith(".rs") or file_name == "tests.rs" or file_name.endswith("_tests.rs"):
                    continue
                path = os.path.join(folder, file_name)
                with open(path, encoding="utf-8") as source:
                    code = blank(source.read())
                for fn_name, line, count in functions(code):
                    if count > bound:
                        found.append((count, f"{path}:{line}", fn_name))
    for count, place, fn_name in sorted(found, reverse=True):
        print(f"{count:5} {place} {fn_name}")
    print(f"{len(found)} non-test functions over {bound} lines")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main())
