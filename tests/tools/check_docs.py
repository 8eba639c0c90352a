# SPDX-License-Identifier: MIT
"""The README and docs/ point only at what the repo has, and the README's commands run.

  python3 check_docs.py --root SRC --bin BIN_DIR

- every relative markdown link ([text](path)) in README.md, CONTRIBUTING.md and docs/*.md
  resolves to a file or directory (relative to the page);
- every backticked repo path (a token starting with a top-level folder of the repo, e.g.
  `hal/canbus/`, `config/policies/extended.fpol`) exists, globs matching at least one file;
- every command of the README's command table answers --help with exit status 0.
Prints each problem and exits 1 if there is any.
"""
import argparse
import glob
import os
import re
import subprocess
import sys

TOP = ("config/", "dbc/", "docs/", "firmware/", "hal/", "sim_host/", "tests/", "tools/",
       "toolchain/", ".ci/")
LINK = re.compile(r"\[[^\]]*\]\(([^)\s#]+)(#[^)]*)?\)")
CODE = re.compile(r"`([^`\s]+)`")
PLACEHOLDER = re.compile(r"<|>|\{|\}|\b[A-Z]{2,}\b|\.\.\.")


def pages(root):
    out = [os.path.join(root, p) for p in ("README.md", "CONTRIBUTING.md")]
    return out + sorted(glob.glob(os.path.join(root, "docs", "*.md")))


def check_page(root, page):
    problems = []
    text = open(page, encoding="utf-8").read()
    rel = os.path.relpath(page, root)
    for m in LINK.finditer(text):
        target = m.group(1)
        if re.match(r"[a-z]+:", target):
            continue  # an external address
        if not os.path.exists(os.path.normpath(os.path.join(os.path.dirname(page), target))):
            problems.append(f"{rel}: link to a missing {target}")
    for m in CODE.finditer(text):
        token = m.group(1).rstrip(".,;:)").split(":")[0]
        if not token.startswith(TOP) or PLACEHOLDER.search(token) or "|" in token:
            continue
        path = os.path.join(root, token)
        if not (glob.glob(path) if "*" in token else os.path.exists(path)):
            problems.append(f"{rel}: names {token}, which the repo does not have")
    return problems


def readme_commands(root):
    text = open(os.path.join(root, "README.md"), encoding="utf-8").read()
    section = text.split("## Commands", 1)[1].split("\n## ", 1)[0]
    return re.findall(r"^\| `(felis(?:-fw)?(?: [a-z]+)?)`", section, re.M)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--bin", required=True)
    args = ap.parse_args()
    problems = []
    for page in pages(args.root):
        problems += check_page(args.root, page)
    commands = readme_commands(args.root)
    if len(commands) < 5:
        problems.append(f"README.md: only {len(commands)} commands found in its command table")
    for cmd in commands:
        words = cmd.split()
        run = subprocess.run([os.path.join(args.bin, words[0]), *words[1:], "--help"],
                             capture_output=True, text=True)
        usage = next((l for l in run.stdout.splitlines() if l.startswith("Usage:")), "")
        sub = " ".join(words[1:])
        if run.returncode != 0 or (sub and f" {sub} " not in usage + " "):
            problems.append(f"README.md: `{cmd} --help` exits {run.returncode} or is not its "
                            f"own help (usage line: {usage!r})")
    for p in problems:
        print(p)
    print(f"check_docs: {len(pages(args.root))} pages, {len(commands)} commands, "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
