#!/usr/bin/env python3
"""Every reference to the docs resolves (docs/tests.md): a cited page `docs/PAGE.md` exists, a
cited section `PAGE.md §N` is a numbered heading of that page ("## N. ..."), and a quoted section
name `docs/PAGE.md, "Name"` (or `PAGE.md "Name"`) is one of its headings or bold lead-ins
("**Name**").
Scans the code (src, include, python, tests, bench, fuzz, tools, experiments, cmake, .ci), the
build files, README.md and the docs themselves. Prints each broken reference and exits 1 when
there is one.

usage: tools/doc_refs.py [ROOT]
"""
import os
import re
import sys

TOPS = ("src", "include", "python", "tests", "bench", "fuzz", "tools", "experiments", "cmake",
        ".ci", "docs")
FILES = ("README.md", "CMakeLists.txt")
EXTS = (".cpp", ".hpp", ".py", ".md", ".cmake", ".txt", ".in", "")
PAGE = re.compile(r"(?<![\w/.-])(?:docs/)?([a-z_]+)\.md\b")
SECTION = re.compile(r"(?<![\w/.-])(?:docs/)?([a-z_]+)\.md,? ?§ ?(\d+)")
NAMED = re.compile(r"(?<![\w/.-])(?:docs/)?([a-z_]+)\.md,? \"([^\"]+)\"")


def sources(root):
    for top in TOPS:
        for d, _, names in os.walk(os.path.join(root, top)):
            if "fixtures" in os.path.relpath(d, root).split(os.sep):
                continue
            for f in sorted(names):
                if f == "doc_refs_test.py":
                    continue  # it names its fixtures' pages, broken on purpose
                if os.path.splitext(f)[1] in EXTS and not f.endswith((".png", ".pdf")):
                    yield os.path.join(d, f)
    for f in FILES:
        yield os.path.join(root, f)


def headings(path):
    """The page's section numbers and titles (headings and bold lead-ins)."""
    numbers, titles = set(), set()
    for line in open(path, encoding="utf-8"):
        m = re.match(r"^#+\s+(.*?)\s*$", line)
        if m:
            title = m.group(1)
            n = re.match(r"(\d+)\.\s+(.*)", title)
            if n:
                numbers.add(n.group(1))
                title = n.group(2)
            titles.add(title)
        for b in re.findall(r"\*\*([^*]+?)\.?\*\*", line):
            titles.add(b)
    return numbers, titles


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..")
    docs = os.path.join(root, "docs")
    pages = {f[:-3]: headings(os.path.join(docs, f)) for f in os.listdir(docs) if f.endswith(".md")}
    bad = []
    for path in sources(root):
        rel = os.path.relpath(path, root)
        try:
            text = open(path, encoding="utf-8").read()
        except (UnicodeDecodeError, FileNotFoundError):
            continue
        for i, line in enumerate(text.splitlines(), 1):
            for m in PAGE.finditer(line):
                if m.group(0).startswith("docs/") and m.group(1) not in pages:
                    bad.append("%s:%d: no page docs/%s.md" % (rel, i, m.group(1)))
        # Sections are cited across line breaks of a comment: the text read as one line, each
        # break and the comment marker after it one space.
        flat = re.sub(r"\s*\n\s*(?:///|//|#|\*)?\s*", " ", text)
        if path.endswith((".cpp", ".hpp")):
            flat = re.sub(r'" "', "", flat)  # adjacent string literals are one string
        for m in SECTION.finditer(flat):
            name, n = m.group(1), m.group(2)
            if name in pages and n not in pages[name][0]:
                bad.append("%s: docs/%s.md has no section %s" % (rel, name, n))
        for m in NAMED.finditer(flat):
            name, title = m.group(1), m.group(2)
            if name in pages and not any(t.startswith(title) for t in pages[name][1]):
                bad.append("%s: docs/%s.md has no section \"%s\"" % (rel, name, title))
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
