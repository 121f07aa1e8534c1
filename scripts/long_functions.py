#!/usr/bin/env python3
"""Lists the functions longer than a limit, longest first.

    scripts/long_functions.py [--limit 60] [--tests] [--check] [FOLDER_OR_FILE ...]

Counts the lines of every function defined at namespace level in the .cc
files given (default: every folder of the repository), from its signature's
first line to its closing brace, blank and comment lines included. It reads
the layout the repository keeps (a definition starts in column 0, its body
ends at a "}" in column 0), not C++: a function written otherwise is missed.
Test files (*_test.cc) are left out unless --tests. With --check it exits
with 1 if any function is over the limit (.ci/run checks the repository).
"""
import argparse
import pathlib
import re
import sys

SKIP = re.compile(r"^(namespace|struct|class|enum|union|using|typedef|template|extern|static_assert|#|//|/\*|\}|TEST)")


def functions(path):
    lines = path.read_text(errors="replace").splitlines()
    k = 0
    while k < len(lines):
        line = lines[k]
        if not line or line[0].isspace() or SKIP.match(line) or "(" not in line:
            k += 1
            continue
        # The signature runs to the line that opens the body (or ends with ';': a declaration).
        j = k
        while j < len(lines) and not lines[j].rstrip().endswith("{") and not lines[j].rstrip().endswith(";"):
            j += 1
        if j >= len(lines) or lines[j].rstrip().endswith(";"):
            k = j + 1
            continue
        end = j
        if not lines[j].rstrip().endswith("}"):
            while end < len(lines) and lines[end].rstrip() != "}":
                end += 1
        name = re.sub(r"\s*\(.*", "", line).split()[-1] if line.split() else line
        yield name, k + 1, end - k + 1
        k = end + 1


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("paths", nargs="*")
    parser.add_argument("--limit", type=int, default=60)
    parser.add_argument("--tests", action="store_true")
    parser.add_argument("--check", action="store_true", help="exit 1 if any is over the limit")
    args = parser.parse_args()
    root = pathlib.Path(__file__).resolve().parent.parent
    paths = [pathlib.Path(p) for p in args.paths] or [
        d for d in sorted(root.iterdir()) if d.is_dir() and not d.name.startswith((".", "build"))]
    files = []
    for p in paths:
        files += sorted(p.rglob("*.cc")) if p.is_dir() else [p]
    found = []
    for f in files:
        if f.name.endswith("_test.cc") and not args.tests:
            continue
        found += [(n, f, line, name) for name, line, n in functions(f) if n > args.limit]
    for n, f, line, name in sorted(found, reverse=True):
        try:
            shown = f.resolve().relative_to(root)
        except ValueError:
            shown = f
        print(f"{n:4d}  {shown}:{line}  {name}")
    print(f"{len(found)} functions over {args.limit} lines", file=sys.stderr)
    if args.check and found:
        sys.exit(1)


if __name__ == "__main__":
    main()
