#!/usr/bin/env python3
"""tools/doc_refs.py on its fixtures (tools/fixtures/doc_refs/): the good references pass, each
broken one is reported (a missing page, a missing numbered section, a missing named section
cited across a comment's line break). Exits 1 with what differs."""
import os
import subprocess
import sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.join(here, "fixtures", "doc_refs")
run = subprocess.run([sys.executable, os.path.join(here, "doc_refs.py"), root],
                     capture_output=True, text=True)
got = sorted(run.stdout.splitlines())
want = sorted(["src/refs.cpp:2: no page docs/gone.md",
               "src/refs.cpp: docs/page.md has no section 2",
               "src/refs.cpp: docs/page.md has no section \"No such section\""])
if run.returncode != 1 or got != want:
    print("exit %d, got %s, want %s" % (run.returncode, got, want))
    sys.exit(1)
