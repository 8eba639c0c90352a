#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""felis under mpirun gives the bytes it gives alone, for any number of ranks.

Short train, improve, eval (with --bound) and plan runs, each without mpirun and under
`mpirun -np 1`, 2 and 3 (oversubscribed on a small machine), must write byte-identical files
and print byte-identical JSON. A training run interrupted under 2 ranks and resumed under 3,
and an eval --bound stopped and continued from its checkpoint under another count, equal the
uninterrupted run. A rank killed mid-run ends the run with mpirun's message, and the
checkpoint left behind still resumes to the same bytes.

usage: mpi_repro.py FELIS MPIRUN WORKDIR
"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

FELIS, MPIRUN, WORK = sys.argv[1], sys.argv[2], sys.argv[3]
LAUNCH = [MPIRUN, "--oversubscribe"] + (["--allow-run-as-root"] if os.geteuid() == 0 else [])
RANKS = (None, 1, 2, 3)  # None: without mpirun


def command(ranks, args, threads):
    base = [FELIS] + args + ["--threads", str(threads)]
    return base if ranks is None else LAUNCH + ["-np", str(ranks)] + base


def run(ranks, args, threads=1):
    p = subprocess.run(command(ranks, args, threads), capture_output=True, text=True,
                       timeout=900)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(command(ranks, args, threads))} exited {p.returncode}\n"
                 f"{p.stderr[-3000:]}")
    return p


def read(path):
    with open(path, "rb") as f:
        return f.read()


def same_files(dirs, names, what):
    for name in names:
        ref = read(os.path.join(dirs[0], name))
        for d in dirs[1:]:
            if read(os.path.join(d, name)) != ref:
                sys.exit(f"FAIL: {what}: {d}/{name} differs from {dirs[0]}/{name}")


def label(ranks):
    return "alone" if ranks is None else f"np{ranks}"


def check_train():
    args = ["train", "--mode", "paper", "--episodes", "24", "--seed", "5", "--batch", "4"]
    dirs = []
    for r in RANKS:
        d = os.path.join(WORK, "train-" + label(r))
        run(r, args + ["--out", d], threads=2 if r is None else 1)
        dirs.append(d)
    same_files(dirs, ["q.f64", "learning.csv", "policy.qtab", "checkpoint.json"], "train")
    return dirs[0]


def check_improve(table):
    args = ["improve", "--policy", table, "--drops", "2", "--iterations", "1", "--seed", "2"]
    dirs = []
    for r in RANKS:
        d = os.path.join(WORK, "improve-" + label(r))
        run(r, args + ["--out", d], threads=2 if r is None else 1)
        dirs.append(d)
    same_files(dirs, ["policy.qtab", "improve.csv", "improve.json"], "improve")


def check_printed(args, what):
    outs = [run(r, args, threads=2 if r is None else 1).stdout for r in RANKS]
    for r, out in zip(RANKS[1:], outs[1:]):
        if out != outs[0]:
            sys.exit(f"FAIL: {what} under {label(r)} printed\n{out}\nalone:\n{outs[0]}")
    json.loads(outs[0])  # the output is the JSON, once (the other ranks print nothing)
    return outs[0]


def wait_for_checkpoint(path, key, at_least, proc):
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and proc.poll() is None:
        try:
            with open(path) as f:
                j = json.load(f)
            done = j[key] if not callable(key) else key(j)
            if done >= at_least:
                return
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.05)
    sys.exit(f"FAIL: {path} never reached {at_least} (run ended: {proc.poll()})")


def check_train_resume_other_count(reference):
    args = ["train", "--mode", "paper", "--episodes", "400", "--seed", "6", "--batch", "4"]
    plain = os.path.join(WORK, "resume-plain")
    run(None, args + ["--out", plain], threads=2)
    d = os.path.join(WORK, "resume-np2")
    proc = subprocess.Popen(command(2, args + ["--out", d, "--checkpoint-every", "0.1"], 1),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for_checkpoint(os.path.join(d, "checkpoint.json"), "episodes_done", 8, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    done = json.load(open(os.path.join(d, "checkpoint.json")))["episodes_done"]
    if "interrupted at episode" not in err or not 8 <= done < 400:
        sys.exit(f"FAIL: SIGINT to mpirun did not save a checkpoint mid-run ({done}):\n{err}")
    run(3, ["train", "--resume", d])
    same_files([plain, d], ["q.f64", "learning.csv", "policy.qtab"], "train resumed under np3")
    note(f"train interrupted under np2 at episode {done}, resumed under np3: same bytes")
    # A rank killed outright: mpirun ends the run, the checkpoint stays whole and resumes.
    k = os.path.join(WORK, "resume-killed")
    proc = subprocess.Popen(command(2, args + ["--out", k, "--checkpoint-every", "0.1"], 1),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for_checkpoint(os.path.join(k, "checkpoint.json"), "episodes_done", 8, proc)
    follower = [p for p in child_ranks(proc.pid) if p[1] == "1"]
    if not follower:
        sys.exit("FAIL: rank 1 of the run to kill not found")
    os.kill(follower[0][0], signal.SIGKILL)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0 or "signal 9" not in err:
        sys.exit(f"FAIL: a killed rank did not end the run with a message ({proc.returncode}):\n"
                 f"{err}")
    run(1, ["train", "--resume", k])
    same_files([plain, k], ["q.f64", "learning.csv", "policy.qtab"], "train after a killed rank")
    note("rank 1 killed under np2: mpirun said so, the checkpoint resumed to the same bytes")


def child_ranks(pid):
    """(pid, OMPI_COMM_WORLD_RANK) of the processes mpirun started."""
    out = []
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            if ppid != pid:
                continue
            env = read(f"/proc/{entry}/environ").split(b"\0")
        except OSError:
            continue
        for kv in env:
            if kv.startswith(b"OMPI_COMM_WORLD_RANK="):
                out.append((int(entry), kv.split(b"=", 1)[1].decode()))
    return out


def check_bound_resume():
    args = ["eval", "--policy", "paper", "--initial", "random:4", "--seed", "4", "--bound",
            "--beam", "1", "--refine", "0", "--json"]
    plain = run(None, args, threads=2).stdout
    ck = os.path.join(WORK, "bound.json")
    proc = subprocess.Popen(command(2, args + ["--checkpoint", ck], 1),
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wait_for_checkpoint(ck, lambda j: len(j["bounds"]), 1, proc)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    held = len(json.load(open(ck))["bounds"])
    if "interrupted" not in err or not 1 <= held < 4:
        sys.exit(f"FAIL: SIGINT did not stop eval --bound mid-run with its bounds saved ({held}):"
                 f"\n{err}")
    resumed = run(3, args + ["--checkpoint", ck])
    if resumed.stdout != plain:
        sys.exit(f"FAIL: eval --bound continued from {held} saved bounds under np3 differs")
    if f"{held} of 4 bounds done" not in resumed.stderr:
        sys.exit(f"FAIL: the continued eval --bound did not read its checkpoint:\n{resumed.stderr}")
    note(f"eval --bound stopped under np2 with {held} of 4 bounds saved, continued under np3: "
         "same output")


START = time.monotonic()


def note(line):
    print(f"[{time.monotonic() - START:6.1f} s] {line}", flush=True)


def main():
    shutil.rmtree(WORK, ignore_errors=True)
    os.makedirs(WORK)
    alone = check_train()
    note("train: same bytes alone and under np 1, 2, 3")
    check_improve(os.path.join(alone, "policy.qtab"))
    note("improve: same bytes alone and under np 1, 2, 3")
    out = check_printed(["eval", "--policy", "paper", "--initial", "random:3", "--seed", "3",
                         "--bound", "--beam", "1", "--refine", "0", "--json"], "eval --bound")
    if json.loads(out)["summary"]["n"] != 3:
        sys.exit("FAIL: eval did not fly its 3 cases")
    note("eval --bound: same output alone and under np 1, 2, 3")
    check_printed(["plan", "--psi0", "150", "--theta0", "5", "--beam", "1", "--refine", "0",
                   "--json"], "plan")
    note("plan: same output alone and under np 1, 2, 3")
    check_train_resume_other_count(alone)
    check_bound_resume()
    print("PASS")


if __name__ == "__main__":
    main()
