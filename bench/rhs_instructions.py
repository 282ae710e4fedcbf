#!/usr/bin/python3
"""Instructions per closed-loop right-hand side, counted by callgrind (docs/speed.md).

usage: bench/rhs_instructions.py [BUILD_DIR] [BENCHMARK_REGEX]

Runs BUILD_DIR/bench/smclab_bench (default build/) under `valgrind --tool=callgrind` with
--benchmark_filter=BENCHMARK_REGEX (default BM_ClosedLoopRhs$: the paper arm, nnbtsmc with tanh,
7 neurons, 18 states) and prints the inclusive instructions of sim::ClosedLoop::CalcRhs per call,
then each function it reaches with at least 1 % of that, per RHS call. Instruction counts do
not depend on the machine's load, which is why they, not times, decide what the RHS costs.
Needs Debian's valgrind.
"""
import os
import re
import subprocess
import sys
import tempfile

ROOT = "smclab::sim::ClosedLoop::CalcRhs("


def parse(path):
    """Per function: self Ir; per (caller, callee): calls and inclusive Ir."""
    names, self_ir, calls, incl = {}, {}, {}, {}
    fn = cfn = None
    pending_calls = None
    file_names = {}

    def name(kind, line):
        m = re.match(kind + r"=\((\d+)\)(?: (.*))?$", line)
        if not m:
            return None
        if m.group(2):
            file_names[m.group(1)] = m.group(2)
        return file_names.get(m.group(1), m.group(1))

    with open(path) as f:
        for line in f:
            line = line.rstrip("\n")
            if line.startswith("fn="):
                fn = name("fn", line)
                names[fn] = True
            elif line.startswith("cfn="):
                cfn = name("cfn", line)
            elif line.startswith("calls="):
                pending_calls = int(line.split("=")[1].split()[0])
            elif line and (line[0].isdigit() or line[0] in "+-*"):
                parts = line.split()
                ir = int(parts[1]) if len(parts) > 1 else 0
                if pending_calls is not None:
                    key = (fn, cfn)
                    calls[key] = calls.get(key, 0) + pending_calls
                    incl[key] = incl.get(key, 0) + ir
                    pending_calls = None
                else:
                    self_ir[fn] = self_ir.get(fn, 0) + ir
    return self_ir, calls, incl


def main():
    build = sys.argv[1] if len(sys.argv) > 1 else "build"
    regex = sys.argv[2] if len(sys.argv) > 2 else "BM_ClosedLoopRhs$"
    exe = os.path.join(build, "bench", "smclab_bench")
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "callgrind.out")
        subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=" + out, exe,
                        "--benchmark_filter=" + regex, "--benchmark_min_time=0.02s"],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self_ir, calls, incl = parse(out)
    roots = [k for k in calls if k[1] and k[1].startswith(ROOT)]
    n = sum(calls[k] for k in roots)
    total = sum(incl[k] for k in roots)
    if n == 0:
        sys.exit("no call of ClosedLoop::CalcRhs was recorded")
    rhs = [k[1] for k in roots][0]
    print("%s: %d calls, %.0f instructions per RHS (inclusive)" % (regex, n, total / n))
    # One level below the RHS and below Solve: where the instructions go.
    print("  %-70s %8.0f" % ("CalcRhs itself", self_ir.get(rhs, 0) / n))
    for (caller, callee), ir in sorted(incl.items(), key=lambda kv: -kv[1]):
        if caller == rhs or caller.startswith("smclab::sim::ClosedLoop::Solve("):
            if ir / n >= 0.01 * total / n:
                short = re.sub(r"\(.*", "", callee)[-70:]
                print("  %-70s %8.0f  (from %s)" % (short, ir / n, re.sub(r"\(.*", "", caller)[-28:]))


if __name__ == "__main__":
    main()
