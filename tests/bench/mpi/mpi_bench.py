#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Throughput of felis over MPI ranks, side by side in one run, and the balance of a run.

1. The same evaluation (the extended policy, random cases, noise and randomization as in
   `felis eval`) under `mpirun -np 1` and `-np 2`, one thread per rank, alternated ABAB so the
   machine's load falls on both alike: cases per second and the ratio np2 / np1.
2. An `eval --bound` over oversubscribed `-np 4`: the per-rank jobs and busy times felis
   reports, where cases cost several-fold different amounts of search.
3. The cost of one drop of the committed improvement recipe (config/policies/README.md), and
   from it what the recipe's 3 x 400 drops would take on 64 cores.

usage: mpi_bench.py FELIS [--cases N] [--bound-cases N] [--repeats N]
"""
import argparse
import os
import re
import subprocess
import sys
import time


def launch(felis, ranks, args):
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks)]
    if os.geteuid() == 0:
        cmd.append("--allow-run-as-root")
    return cmd + [felis] + args + ["--threads", "1"]


def timed(cmd):
    start = time.monotonic()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)} exited {p.returncode}:\n{p.stderr[-2000:]}")
    return time.monotonic() - start, p


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("felis")
    ap.add_argument("--cases", type=int, default=40, help="cases per throughput run")
    ap.add_argument("--bound-cases", type=int, default=8, help="cases of the -np 4 bound run")
    ap.add_argument("--repeats", type=int, default=2, help="ABAB pairs")
    ap.add_argument("--refine", type=int, default=1, help="refinement sweeps of the bound search")
    ap.add_argument("--improve-drops", type=int, default=4, help="drops of the recipe to time")
    a = ap.parse_args()
    cores = os.cpu_count()
    print(f"machine: {cores} cores, load average {os.getloadavg()[0]:.1f} at the start")
    flights = ["eval", "--policy", "extended", "--initial", f"random:{a.cases}", "--randomize",
               "10", "--json"]
    rate = {1: [], 2: []}
    for _ in range(a.repeats):
        for ranks in (1, 2):
            wall, _ = timed(launch(a.felis, ranks, flights))
            rate[ranks].append(a.cases / wall)
    for ranks in (1, 2):
        r = rate[ranks]
        print(f"eval, {a.cases} cases, np {ranks} x 1 thread: "
              + ", ".join(f"{x:.1f}" for x in r) + f" cases/s (best {max(r):.1f})")
    print(f"throughput np2 / np1: {max(rate[2]) / max(rate[1]):.2f} "
          f"(best of {a.repeats} each, same run)")
    bound = ["eval", "--policy", "extended", "--initial", f"random:{a.bound_cases}",
             "--randomize", "10", "--bound", "--refine", str(a.refine), "--json"]
    wall, p = timed(launch(a.felis, 4, bound))
    print(f"eval --bound, {a.bound_cases} cases, np 4 x 1 thread on {cores} cores: {wall:.1f} s")
    for line in p.stderr.splitlines():
        if re.match(r"^(rank \d+:|balance:)", line):
            print("  " + line)
    if a.improve_drops > 0:
        improve_cost(a)


def improve_cost(a):
    policies = os.path.join(os.path.dirname(__file__), "..", "..", "..", "config", "policies")
    out = os.path.join(os.environ.get("TMPDIR", "/tmp"), f"felis-mpi-bench-{os.getpid()}")
    recipe = ["improve", "--policy", os.path.join(policies, "extended-sarsa.qtab"), "--drops",
              str(a.improve_drops), "--seed", "900", "--margin", "2", "--min-samples", "6",
              "--out", out, "--force"]
    wall, p = timed(launch(a.felis, 2, recipe))
    busy = jobs = 0.0
    for line in p.stderr.splitlines():
        m = re.match(r"^rank \d+: (\d+) jobs, busy ([\d.]+) s", line)
        if m:
            jobs += float(m.group(1))
            busy += float(m.group(2))
    subprocess.run(["rm", "-rf", out], check=False)
    per_drop = busy / max(jobs, 1)
    drops, cores = 3 * 400, 64
    rounds = 3 * -(-400 // cores)  # one drop per worker a round
    print(f"improve recipe, {a.improve_drops} drops on np 2 x 1 thread: {wall:.1f} s, "
          f"{per_drop:.1f} thread-seconds per drop")
    print(f"the recipe's {drops} drops on {cores} cores: {drops * per_drop / cores / 60:.1f} min "
          f"if perfectly balanced; {rounds} rounds of one drop per core, "
          f"{rounds * per_drop / 60:.1f} min at the mean drop (a round waits for its slowest)")


if __name__ == "__main__":
    main()
