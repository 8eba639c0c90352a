# SPDX-License-Identifier: MIT
"""Target benchmark: flash, RAM, max stack and exact instruction counts per controller tick
on the emulated Cortex-M4F and Cortex-M3 (QEMU has no cycle counter; a TCG plugin counts
executed guest instructions, tests/bench/target/insncount.c, built here with the host cc).

  python3 tests/bench/target/target_bench.py [--presets cortex-m4 cortex-m3] [--no-build]
                                             [--profile N] [--json OUT] [--baseline REV]
  python3 tests/bench/target/target_bench.py --selftest --build-dir build/cortex-m4

Per preset it (re)builds the tree (cmake --preset P; cmake --build --preset P), reads the
size/stack report of felis-fw.elf (bin/felis-fw.size.json, written POST_BUILD by
toolchain/size_report.py) and runs the golden-vector replay image (recorded falls through
Controller::Step, the same runs ctest checks bit for bit; by default the extended policy's
closed-loop falls from four starts, tests/data/golden_extended_*.bin) with the plugin. Each Step() is
bracketed by marker calls and tagged held / falling (no policy decision) / policy / landed;
the markers' own overhead (an empty region) is subtracted, so the figures are the
instructions of Step() itself, callees included.
--baseline REV also builds and measures git revision REV (exported with git archive into
build/target-bench/baseline-REV, its own build trees there; the work tree is not touched) and
prints both side by side: the before/after of a change in one run.
--selftest only checks the plugin: a 100-NOP region must count exactly 100 (ctest smoke run).
--pil FELIS measures the flight image itself in closed loop instead: felis-fw.elf flies the
Bullet plant under `FELIS pil` (lockstep over slcan) from psi0 180, 90 and -45 deg with the
plugin counting every Controller::Step() call (call=, no markers needed), split into held /
falling / policy / landed by the release and impact ticks the image reports; plus the whole
image's instructions per lockstep step (the slcan port's RX interrupt and line decoding,
the CAN board, the controller).
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", "..", ".."))
QEMU_RUN = os.path.join(ROOT, "toolchain", "qemu-run.sh")
MACHINES = {"mps2-an386": "cortex-m4", "mps2-an385": "cortex-m3"}
KINDS = ("calib", "held", "falling", "policy", "landed", "nop100")
AIM_TICK = 1000    # instructions, 1 kHz tick averaged over a fall
AIM_POLICY = 2000  # instructions, policy tick


def build_plugin(out_dir):
    src = os.path.join(HERE, "insncount.c")
    lib = os.path.join(out_dir, "libfelis_insncount.so")
    if not os.path.exists(lib) or os.path.getmtime(lib) < os.path.getmtime(src):
        os.makedirs(out_dir, exist_ok=True)
        cc = os.environ.get("CC", "cc")
        subprocess.run([cc, "-O2", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC", "-o", lib,
                        src], check=True)
    return lib


def board_of(build_dir):
    with open(os.path.join(build_dir, "CMakeCache.txt"), encoding="utf-8") as f:
        m = re.search(r"^FELIS_BOARD:\w+=(\S+)", f.read(), re.M)
    if not m:
        sys.exit(f"{build_dir}: not a felis cross build tree (no FELIS_BOARD)")
    return m.group(1)


def run_counted(build_dir, plugin, elf, args=(), profile=0):
    """Runs elf under the plugin; returns {kind: (n, sum, min, max)}, the guest's output and
    the profile [(count, symbol)] (empty unless profile > 0)."""
    tags = ",".join("tag=" + k for k in KINDS) + (f",profile={profile}" if profile else "")
    proc = subprocess.run(
        [QEMU_RUN, "--machine", board_of(build_dir), "--plugin", f"{plugin},{tags}", elf,
         *args], capture_output=True, text=True, timeout=600)
    if proc.returncode != 0:
        sys.exit(f"{elf} exited {proc.returncode}:\n{proc.stdout}{proc.stderr}")
    stats = {}
    for m in re.finditer(r"insncount: kind=(\w+) n=(\d+) sum=(\d+) min=(\d+) max=(\d+)",
                         proc.stderr):
        stats[m.group(1)] = tuple(int(m.group(i)) for i in range(2, 6))
    if stats.get("calib", (0,))[0] < 1:
        sys.exit(f"{elf}: no calibration region counted:\n{proc.stderr}")
    prof = [(int(m.group(1)), m.group(2)) for m in
            re.finditer(r"insncount: profile count=(\d+) sym=(\S+)", proc.stderr)]
    return stats, proc.stdout, prof


def demangle(names):
    try:
        out = subprocess.run(["c++filt"], input="\n".join(names), capture_output=True,
                             text=True, check=True).stdout.splitlines()
        return out if len(out) == len(names) else names
    except (OSError, subprocess.CalledProcessError):
        return names


def corrected(stats, kind):
    """(n, mean, min, max) of kind with the marker overhead removed."""
    n, total, lo, hi = stats.get(kind, (0, 0, 0, 0))
    calib = stats["calib"][1] // stats["calib"][0]
    if n == 0:
        return 0, 0.0, 0, 0
    return n, total / n - calib, lo - calib, hi - calib


def default_falls(bindir, root):
    """The extended-policy closed-loop falls when the tree has them, else the tree's bench fall
    (an older revision measured with --baseline)."""
    extended = sorted(glob.glob(os.path.join(root, "tests", "data", "golden_extended_*.bin")))
    if extended:
        return extended
    with open(os.path.join(bindir, "target_golden_replay.args"), encoding="utf-8") as f:
        return f.read().split()


def merge(a, b):
    """Sums per-kind (n, sum, min, max) over several runs."""
    out = dict(a)
    for k, (n, total, lo, hi) in b.items():
        if k in out:
            n0, t0, lo0, hi0 = out[k]
            out[k] = (n0 + n, t0 + total, min(lo0, lo), max(hi0, hi))
        else:
            out[k] = (n, total, lo, hi)
    return out


def merge_profile(a, b):
    counts = {}
    for count, sym in a + b:
        counts[sym] = counts.get(sym, 0) + count
    return sorted(((c, s) for s, c in counts.items()), reverse=True)[:max(len(a), len(b))]


def selftest(build_dir, plugin):
    elf = os.path.join(build_dir, "bin", "target_insncount_selftest.elf")
    stats, _, _ = run_counted(build_dir, plugin, elf)
    n, mean, lo, hi = corrected(stats, "nop100")
    print(f"insncount self-test on {board_of(build_dir)}: {n} regions of 100 NOPs counted "
          f"min {lo} max {hi} (calib {stats['calib'][1]})")
    return 0 if n == 5 and lo == 100 and hi == 100 else 1


def bench(preset, build_dir, plugin, do_build, profile, root=ROOT, label=None, falls=None):
    label = label or preset
    if do_build:
        if not os.path.exists(os.path.join(build_dir, "CMakeCache.txt")):
            subprocess.run(["cmake", "--preset", preset], cwd=root, check=True,
                           stdout=subprocess.DEVNULL)
        subprocess.run(["cmake", "--build", "--preset", preset], cwd=root, check=True,
                       stdout=subprocess.DEVNULL)
    bindir = os.path.join(build_dir, "bin")
    with open(os.path.join(bindir, "felis-fw.size.json"), encoding="utf-8") as f:
        size = json.load(f)
    replay = os.path.join(bindir, "target_golden_replay.elf")
    falls = falls or default_falls(bindir, root)
    stats, prof = {}, []
    for fall in falls:
        one, _, one_prof = run_counted(build_dir, plugin, replay, [fall], profile)
        stats = merge(stats, one)
        prof = merge_profile(prof, one_prof)
    print(f"[{label}] falls: {', '.join(os.path.basename(f) for f in falls)}")
    rows = {k: corrected(stats, k) for k in ("held", "falling", "policy", "landed")}
    n_f, mean_f, _, _ = rows["falling"]
    n_p, mean_p, _, _ = rows["policy"]
    fall_mean = (mean_f * n_f + mean_p * n_p) / max(1, n_f + n_p)
    print(f"[{label}] felis-fw.elf ({board_of(build_dir)}): flash {size['flash_b']} B, "
          f"RAM {size['ram_b']} B (data {size['data_b']} + bss {size['bss_b']} + stack "
          f"reserve {size['stack_reserved_b']}), max stack {size['max_stack_b']} B "
          f"(main {size['main_stack_b']} + ISR {size['isr_stack_b']})")
    print(f"[{label}] instructions per Controller::Step() (exact, QEMU TCG plugin):")
    for kind, (n, mean, lo, hi) in rows.items():
        print(f"[{label}]   {kind:8s} n={n:5d} mean {mean:8.1f} min {lo:6d} max {hi:6d}")
    print(f"[{label}]   whole fall (falling+policy ticks) mean {fall_mean:.1f} "
          f"(aim < {AIM_TICK}); policy max {rows['policy'][3]} (aim < {AIM_POLICY})")
    if prof:
        ticks = sum(r[0] for r in rows.values())
        print(f"[{label}] where Step() spends them (instructions per tick over all {ticks} "
              f"ticks, top {len(prof)} functions):")
        for (count, _), name in zip(prof, demangle([p[1] for p in prof])):
            print(f"[{label}]   {count / max(1, ticks):8.1f}  {name[:90]}")
    return {"preset": preset, "size": size, "ticks": rows, "fall_mean": fall_mean,
            "profile": prof}


PIL_STARTS = ("180", "90", "-45")
STEP_SYMBOL = "_ZN5felis2fw10Controller4Step"


def pil_bench(preset, build_dir, plugin, felis, do_build):
    """Instructions per Controller::Step() of felis-fw.elf flying closed loop under felis pil."""
    if do_build:
        subprocess.run(["cmake", "--build", build_dir, "--target", "felis-fw"], check=True,
                       stdout=subprocess.DEVNULL)
    elf = os.path.join(build_dir, "bin", "felis-fw.elf")
    work = os.path.join(build_dir, "pil-bench")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "plugin.log")
    wrapper = os.path.join(work, "qemu-with-plugin.sh")
    with open(wrapper, "w", encoding="utf-8") as f:
        f.write(f"#!/bin/sh\nexec qemu-system-arm -plugin '{plugin},call={STEP_SYMBOL}' "
                f"-d plugin -D '{log}' \"$@\"\n")
    os.chmod(wrapper, 0o755)
    phases = {k: [] for k in ("held", "falling", "policy", "landed")}
    per_step = []
    for psi0 in PIL_STARTS:
        proc = subprocess.run([felis, "pil", "--image", elf, "--qemu", wrapper, "--json",
                               f"--psi0={psi0}"], capture_output=True, text=True, timeout=600)
        if proc.returncode not in (0, 2):
            sys.exit(f"felis pil exit {proc.returncode}:\n{proc.stderr}")
        m = re.search(r"ticks (\d+), phase \d+, release tick (\d+), impact tick (\d+)",
                      proc.stderr)
        text = open(log, encoding="utf-8").read()
        c = re.search(r"insncount: call_counts=([\d,]+)", text)
        total = re.search(r"insncount: total=(\d+)", text)
        if not m or not c or not total:
            sys.exit(f"felis pil --psi0 {psi0}: no tick counts:\n{proc.stderr}\n{text[:2000]}")
        ticks, release, impact = (int(g) for g in m.groups())
        counts = [int(x) for x in c.group(1).split(",")]
        if len(counts) != ticks:
            sys.exit(f"{len(counts)} Step() calls counted for {ticks} ticks")
        for t, n in enumerate(counts):
            if t < release:
                phases["held"].append(n)
            elif t >= impact:
                phases["landed"].append(n)
            elif (t - release) % 100 == 0:  # a policy decision every 100 ms from release
                phases["policy"].append(n)
            else:
                phases["falling"].append(n)
        per_step.append(int(total.group(1)) / ticks)
    label = f"{preset} pil"
    print(f"[{label}] instructions per Controller::Step() of felis-fw.elf in closed loop "
          f"(felis pil, psi0 {', '.join(PIL_STARTS)} deg; exact, QEMU TCG plugin):")
    rows = {}
    for kind, v in phases.items():
        rows[kind] = (len(v), sum(v) / max(1, len(v)), min(v or [0]), max(v or [0]))
        n, mean, lo, hi = rows[kind]
        print(f"[{label}]   {kind:8s} n={n:5d} mean {mean:8.1f} min {lo:6d} max {hi:6d}")
    fall = phases["falling"] + phases["policy"]
    fall_mean = sum(fall) / max(1, len(fall))
    print(f"[{label}]   whole fall (falling+policy ticks) mean {fall_mean:.1f}; the whole image "
          f"per lockstep step (port, CAN board, controller) "
          f"{', '.join(f'{x:.0f}' for x in per_step)}")
    return {"preset": preset, "pil_ticks": rows, "pil_fall_mean": fall_mean,
            "pil_image_per_step": per_step}


def export_revision(rev):
    """The tree of git revision rev under build/target-bench/baseline-<sha> (kept between
    runs, so its build trees are incremental)."""
    sha = subprocess.run(["git", "rev-parse", "--short", rev], cwd=ROOT, check=True,
                         capture_output=True, text=True).stdout.strip()
    src = os.path.join(ROOT, "build", "target-bench", f"baseline-{sha}")
    if not os.path.exists(os.path.join(src, "CMakePresets.json")):
        os.makedirs(src, exist_ok=True)
        archive = subprocess.run(["git", "archive", "--format=tar", sha], cwd=ROOT, check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", src], input=archive, check=True)
    return src


def compare(rev, base, results):
    print(f"before ({rev}) -> after (work tree):")
    print(f"{'':30s}" + "".join(f"{r['preset']:>26s}" for r in results))

    def row(name, get):
        cells = "".join(f"{get(b):>11} -> {get(r):<11}  " for b, r in zip(base, results))
        print(f"{name:30s}{cells}")

    row("flash B", lambda r: r["size"]["flash_b"])
    row("RAM B", lambda r: r["size"]["ram_b"])
    row("max stack B", lambda r: r["size"]["max_stack_b"])
    for kind in ("held", "falling", "policy", "landed"):
        row(f"{kind} tick mean", lambda r, k=kind: f"{r['ticks'][k][1]:.1f}")
        row(f"{kind} tick max", lambda r, k=kind: r["ticks"][k][3])
    row("whole fall mean (aim < 1000)", lambda r: f"{r['fall_mean']:.1f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--presets", nargs="*", default=["cortex-m4", "cortex-m3"])
    ap.add_argument("--no-build", action="store_true", help="use the trees as they are")
    ap.add_argument("--selftest", action="store_true")
    ap.add_argument("--build-dir", help="with --selftest: the cross build tree")
    ap.add_argument("--json", help="write the figures to this file")
    ap.add_argument("--baseline", metavar="REV",
                    help="also measure git revision REV and print before/after")
    ap.add_argument("--falls", nargs="*", metavar="GOLDEN",
                    help="golden falls to replay (default: tests/data/golden_extended_*.bin, "
                    "the extended policy's closed-loop falls from several starts)")
    ap.add_argument("--profile", type=int, default=0, metavar="N",
                    help="also print the N functions Step() spends most instructions in")
    ap.add_argument("--pil", metavar="FELIS",
                    help="measure felis-fw.elf flying closed loop under FELIS pil instead")
    args = ap.parse_args()
    if args.selftest:
        build_dir = os.path.abspath(args.build_dir)
        return selftest(build_dir, build_plugin(os.path.join(build_dir, "bench")))
    plugin = build_plugin(os.path.join(ROOT, "build", "target-bench"))
    if args.pil:
        results = [pil_bench(p, os.path.join(ROOT, "build", p), plugin,
                             os.path.abspath(args.pil), not args.no_build) for p in args.presets]
        if args.json:
            with open(args.json, "w", encoding="utf-8") as f:
                json.dump(results, f, indent=1)
        return 0
    falls = [os.path.abspath(f) for f in args.falls] if args.falls else None
    results = [bench(p, os.path.join(ROOT, "build", p), plugin, not args.no_build, args.profile,
                     falls=falls) for p in args.presets]
    if args.baseline:
        src = export_revision(args.baseline)
        base = [bench(p, os.path.join(src, "build", p), plugin, True, 0, root=src,
                      label=f"{p} @{args.baseline}") for p in args.presets]
        compare(args.baseline, base, results)
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
