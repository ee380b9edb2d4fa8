#!/usr/bin/python3
"""Checks the size limits of the package's C++ sources.

Lists every file under src/ with more than MAX_FILE_LINES lines and every function longer than
MAX_FUNCTION_LINES lines, and exits 1 when one of them is not on the allow-lists below (or when an entry of
those lists is no longer needed).

The function finder reads the package's style (Allman braces, namespaces not indented): a function defined at
namespace scope opens with a "{" alone in column 0 and closes with the next "}" in column 0. Member functions
defined inside a class body are not measured. A function's length is the line count clang-tidy's
readability-function-size gives it (LineThreshold): from the opening brace's line to the line before the
closing brace.

Usage: scripts/check_sizes.py [--root DIR]
"""

import argparse
import os
import re
import sys

MAX_FILE_LINES = 500
MAX_FUNCTION_LINES = 120

# Files allowed over MAX_FILE_LINES, and functions allowed over MAX_FUNCTION_LINES ("file:function name"),
# each with the reason. Empty: every file and function is within the limits. An entry that is no longer
# needed is an error too, so that the lists never outlive their reasons.
ALLOWED_LONG_FILES = {}
ALLOWED_LONG_FUNCTIONS = {}

SOURCE_SUFFIXES = (".cpp", ".cc", ".h", ".hpp")


def count_lines(path):
    with open(path, "rb") as f:
        return sum(1 for _ in f)


def source_files(root):
    src = os.path.join(root, "src")
    for folder, dirs, files in os.walk(src):
        dirs.sort()
        for name in sorted(files):
            if name.endswith(SOURCE_SUFFIXES):
                path = os.path.join(folder, name)
                yield os.path.relpath(path, root).replace(os.sep, "/"), path


SIGNATURE_END = re.compile(r"\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[\w:<>,\s*&]+)?$")


def long_functions(path, limit):
    """(first line, length, signature) of each namespace-scope function longer than limit lines."""
    with open(path, encoding="utf-8", errors="replace") as f:
        lines = f.read().split("\n")
    found = []
    k = 0
    while k < len(lines):
        if lines[k] == "{" and k > 0 and not lines[k - 1].startswith(("namespace", "struct", "class", "enum")):
            # The signature: back to the previous blank line, comment or closing brace.
            s = k - 1
            while s > 0 and lines[s - 1].strip() and not lines[s - 1].lstrip().startswith(("//", "*", "/*", "}")) \
                    and not lines[s - 1].endswith(";"):
                s -= 1
            signature = " ".join(x.strip() for x in lines[s:k])
            end = k + 1
            while end < len(lines) and lines[end] != "}" and not lines[end].startswith("};"):
                end += 1
            length = end - k
            if "(" in signature and length > limit and not signature.startswith(("struct", "class", "enum")):
                found.append((s + 1, length, signature[:100]))
            k = end
        k += 1
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."),
                        help="the package root (default: this script's parent folder)")
    args = parser.parse_args()
    root = os.path.abspath(args.root)
    if not os.path.isdir(os.path.join(root, "src")):
        print("check_sizes: %s has no src/ folder" % root, file=sys.stderr)
        return 2

    errors = 0
    files = functions = 0
    seen = set()
    for rel, path in source_files(root):
        files += 1
        n = count_lines(path)
        if n > MAX_FILE_LINES:
            if rel in ALLOWED_LONG_FILES:
                seen.add(rel)
                print("%s: %d lines (allowed: %s)" % (rel, n, ALLOWED_LONG_FILES[rel]))
            else:
                errors += 1
                print("%s: %d lines, over the limit of %d" % (rel, n, MAX_FILE_LINES))
        if rel.endswith(".cpp"):
            for line, length, signature in long_functions(path, MAX_FUNCTION_LINES):
                functions += 1
                key = "%s:%s" % (rel, signature.split("(")[0].split()[-1])
                if key in ALLOWED_LONG_FUNCTIONS:
                    seen.add(key)
                    print("%s:%d: function of %d lines (allowed: %s)" % (rel, line, length, ALLOWED_LONG_FUNCTIONS[key]))
                else:
                    errors += 1
                    print("%s:%d: function of %d lines, over the limit of %d: %s"
                          % (rel, line, length, MAX_FUNCTION_LINES, signature))
    for key in sorted((set(ALLOWED_LONG_FILES) | set(ALLOWED_LONG_FUNCTIONS)) - seen):
        errors += 1
        print("%s: on an allow-list but within the limits now: drop its entry" % key)

    if errors:
        print("check_sizes: %d problem(s) (the allow-lists are in %s)" % (errors, os.path.abspath(__file__)),
              file=sys.stderr)
        return 1
    print("%d files of src/ within %d lines, their functions within %d lines" % (files, MAX_FILE_LINES,
                                                                               MAX_FUNCTION_LINES))
    return 0


if __name__ == "__main__":
    sys.exit(main())
