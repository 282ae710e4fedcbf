#!/usr/bin/env python3
"""The house rules that a reader feels (docs/tests.md): in src/, include/, python/, tests/,
bench/, fuzz/ and tools/, no function longer than --max-function lines, no class, struct or union
body longer than --max-class, no file longer than --max-file.

A function is found the way clang-format lays this code out: a line that ends with '{' at
namespace level (column 0) or as a member defined in a class (column 2), that is not a
namespace, class, struct, enum, union or extern block, and the '}' that closes it at the same
indentation. Python functions are 'def' blocks, measured to the next line at their indentation
or less. Prints each offender and exits 1 when there is one.

usage: tools/house.py [--max-function 120] [--max-class 500] [--max-file 600] [ROOT]
"""
import argparse
import os
import re
import sys

BLOCK = re.compile(r"^(template\s*<.*>\s*)?(namespace|class|struct|enum|union|extern)\b", re.S)
CLASS = re.compile(r"^(template\s*<.*>\s*)?(class|struct|union)\b", re.S)
# A constructor's member-initialiser list: ") : name" or ") noexcept : name" (not "::").
ACCESS = re.compile(r"\s*(public|private|protected)\s*:(?!:)")
INIT = re.compile(r"\)\s*(noexcept\s*)?:(?!:)")


def strip_cpp(text):
    """The text with comments, string and character literals blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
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
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif text.startswith('R"', i):
            k = text.find("(", i)
            delim = ")" + text[i + 2:k] + '"'
            j = text.find(delim, k)
            j = n if j < 0 else j + len(delim)
            out.append("".join(ch if ch == "\n" else " " for ch in text[i:j]))
            i = j
        elif c in "\"'":
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == "\\" else 1
            out.append(c + " " * (j - i - 1) + c)
            i = j + 1
        else:
            out.append(c)
            i += 1
    return "".join(out)


def cpp_functions(path, lines):
    """Bodies whose header (the text since the last ';', '{' or '}') holds a '(' and opens at
    namespace or class level: free functions, member functions, the pybind11 module body; and
    class, struct and union bodies at namespace level, as ("class", ...) entries. A brace inside
    the header's open parentheses (a `= {}` default argument, a lambda argument) or after a
    constructor's member-initialiser colon (`: a_{x}, b_{y} {`) is an initialiser, not a body."""
    text = strip_cpp("".join(" " * (len(l) - 1) + "\n" if l.lstrip().startswith("#") else l
                             for l in lines))
    out, stack, header_start = [], [], 0  # stack: (kind, offset of its header's start)
    for k, c in enumerate(text):
        if c == "{":
            header = text[header_start:k].strip()
            outer = stack[-1][0] if stack else "block"
            if outer in ("block", "class") and (header.count("(") > header.count(")") or
                                                INIT.search(header) and not header.endswith(")")
                                                and re.search(r"[\w>]$", header)):
                stack.append(("init", header_start))
                continue
            if outer in ("block", "class") and "(" in header and not BLOCK.match(header) \
                    and not header.endswith("="):
                kind = "function"
            elif outer == "block" and CLASS.match(header):
                kind = "class"
            elif outer in ("block", "class") and (BLOCK.match(header) or not header):
                kind = "block" if outer == "block" else "inner"
            else:
                kind = "inner"
            raw = text[header_start:k]
            label = ACCESS.match(raw)  # "public:" before a member is not part of it
            skip = label.end() if label else 0
            first = header_start + skip + (len(raw[skip:]) - len(raw[skip:].lstrip()))
            stack.append((kind, first))
            header_start = k + 1
        elif c == "}":
            kind, first = stack.pop() if stack else ("block", 0)
            if kind == "init":
                continue
            if kind in ("function", "class"):
                l0 = text.count("\n", 0, first) + 1
                l1 = text.count("\n", 0, k) + 1
                name = lines[l0 - 1].strip()[:70]
                out.append((path, l0, l1 - l0 + 1, name if kind == "function" else "class " + name))
            header_start = k + 1
        elif c == ";":
            header_start = k + 1
    return out


def py_functions(path, lines):
    out = []
    for i, line in enumerate(lines):
        m = re.match(r"^(\s*)def\s+(\w+)", line)
        if not m:
            continue
        indent = len(m.group(1))
        j = i + 1
        while j < len(lines) and (not lines[j].strip() or
                                  len(lines[j]) - len(lines[j].lstrip()) > indent):
            j += 1
        while j > i + 1 and not lines[j - 1].strip():
            j -= 1
        out.append((path, i + 1, j - i, "def " + m.group(2)))
    return out


TOPS = ("src", "include", "python", "tests", "bench", "fuzz", "tools")


def measure(root, tops=TOPS):
    """(functions, classes, files): each as (path, first line, lines, name), over every C++ and
    Python source under `tops` of `root`."""
    funcs, classes, files = [], [], []
    for top in tops:
        for d, _, names in os.walk(os.path.join(root, top)):
            if "fixtures" in os.path.relpath(d, root).split(os.sep):
                continue  # tools/fixtures/: house_test.py's shapes, measured there
            for f in sorted(names):
                if not f.endswith((".cpp", ".hpp", ".py")):
                    continue
                p = os.path.join(d, f)
                rel = os.path.relpath(p, root)
                lines = open(p, encoding="utf-8").readlines()
                files.append((rel, 1, len(lines), f))
                if f.endswith(".py"):
                    funcs += py_functions(rel, lines)
                    continue
                for entry in cpp_functions(rel, lines):
                    (classes if entry[3].startswith("class ") else funcs).append(entry)
    return funcs, classes, files


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--max-function", type=int, default=120)
    ap.add_argument("--max-class", type=int, default=500)
    ap.add_argument("--max-file", type=int, default=600)
    ap.add_argument("--report", action="store_true", help="list the 15 longest functions")
    ap.add_argument("root", nargs="?", default=os.path.join(os.path.dirname(__file__), ".."))
    a = ap.parse_args()
    funcs, classes, files = measure(a.root)
    bad = []
    for path, _, n, _ in files:
        if n > a.max_file:
            bad.append("%s: %d lines (a file holds at most %d)" % (path, n, a.max_file))
    for path, line, n, name in classes:
        if n > a.max_class:
            bad.append("%s:%d: %d lines (a class holds at most %d): %s"
                       % (path, line, n, a.max_class, name[6:]))
    for path, line, n, name in funcs:
        if n > a.max_function:
            bad.append("%s:%d: %d lines (a function holds at most %d): %s"
                       % (path, line, n, a.max_function, name))
    if a.report:
        for path, line, n, name in sorted(funcs, key=lambda f: -f[2])[:15]:
            print("%4d  %s:%d  %s" % (n, path, line, name))
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
