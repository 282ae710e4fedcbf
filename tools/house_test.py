#!/usr/bin/env python3
"""tools/house.py on its fixtures (tools/fixtures/house/): a constructor with brace member
initialisers, a member function and a free function with `= {}` default arguments are measured
as the functions they are, and a class body as a class. Exits 1 with what differs."""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import house  # noqa: E402

root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "fixtures", "house")
funcs, classes, files = house.measure(root, tops=("src",))
got = sorted((line, n) for _, line, n, _ in funcs)
want = [(8, 7), (16, 6), (29, 5)]  # Widget(int, int), Sum, Free: first line and length
failures = []
if got != want:
    failures.append("functions: got %s, want %s" % (got, want))
if [(line, n) for _, line, n, _ in classes] != [(6, 22)]:
    failures.append("classes: got %s, want [(6, 22)]" % [(l, n) for _, l, n, _ in classes])
if [n for _, _, n, _ in files] != [35]:
    failures.append("files: got %s" % files)
for f in failures:
    print(f)
sys.exit(1 if failures else 0)
