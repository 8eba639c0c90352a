# SPDX-License-Identifier: MIT
"""The README and docs/ point only at what the repo has, and the README's commands run.

  python3 check_docs.py --root SRC --bin BIN_DIR

- every relative markdown link ([text](path)) in README.md, CONTRIBUTING.md and docs/*.md
  resolves to a file or directory (relative to the page);
- every backticked repo path (a token starting with a top-level folder of the repo, e.g.
  `hal/canbus/`, `config/policies/extended.fpol`) exists, globs matching at least one file;
- every path of the README's layout block (the `## Layout` section) exists;
- every row of the README's command table names a command, and every command there and in
  docs/commands.md answers `felis <cmd> --help` (or `felis-fw --help`) with exit status 0 and its
  own usage line; every subcommand `felis --help` lists is in the README's table.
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


def section(text, title):
    return text.split("\n## " + title, 1)[1].split("\n## ", 1)[0]


def table_commands(text, page, problems):
    """The command of each row of the first table in `text` (rows after the header)."""
    rows = [l for l in text.splitlines() if l.startswith("|")][2:]
    out = []
    for row in rows:
        m = re.match(r"\| `(felis(?:-fw)?(?: [a-z]+)?)[ `]", row)
        if m:
            out.append(m.group(1))
        else:
            problems.append(f"{page}: a command table row names no command: {row[:60]!r}")
    return out


def layout_paths(root, problems):
    """Every path listed in the README's layout block exists."""
    text = open(os.path.join(root, "README.md"), encoding="utf-8").read()
    n = 0
    for line in section(text, "Layout").splitlines():
        if not line.startswith("    "):
            continue
        for token in re.split(r"\s{2,}", line.strip(), maxsplit=1)[0].split():
            n += 1
            if not os.path.exists(os.path.join(root, token.rstrip("/"))):
                problems.append(f"README.md: the layout names {token}, which the repo does not have")
    if n < 5:
        problems.append(f"README.md: only {n} paths found in its layout block")


def felis_subcommands(bin_dir):
    run = subprocess.run([os.path.join(bin_dir, "felis"), "--help"], capture_output=True, text=True)
    subs = run.stdout.split("Subcommands:", 1)[-1] if "Subcommands:" in run.stdout else ""
    return re.findall(r"^  ([a-z]+)\b", subs, re.M)


def check_help(bin_dir, cmd, page):
    words = cmd.split()
    run = subprocess.run([os.path.join(bin_dir, words[0]), *words[1:], "--help"],
                         capture_output=True, text=True)
    usage = next((l for l in run.stdout.splitlines() if l.startswith("Usage:")), "")
    sub = " ".join(words[1:])
    if run.returncode != 0 or (sub and f" {sub} " not in usage + " "):
        return [f"{page}: `{cmd} --help` exits {run.returncode} or is not its own help "
                f"(usage line: {usage!r})"]
    return []


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--bin", required=True)
    args = ap.parse_args()
    problems = []
    for page in pages(args.root):
        problems += check_page(args.root, page)
    layout_paths(args.root, problems)
    readme = open(os.path.join(args.root, "README.md"), encoding="utf-8").read()
    commands = table_commands(section(readme, "Commands"), "README.md", problems)
    full = open(os.path.join(args.root, "docs", "commands.md"), encoding="utf-8").read()
    documented = table_commands(full, "docs/commands.md", problems)
    if len(commands) < 5 or len(documented) < 5:
        problems.append(f"only {len(commands)} commands in the README's table, "
                        f"{len(documented)} in docs/commands.md's")
    for cmd in commands:
        problems += check_help(args.bin, cmd, "README.md")
    for cmd in sorted(set(documented) - set(commands)):
        problems += check_help(args.bin, cmd, "docs/commands.md")
    subs = felis_subcommands(args.bin)
    if len(subs) < 5:
        problems.append(f"`felis --help` lists only {len(subs)} subcommands")
    for sub in subs:
        if f"felis {sub}" not in commands:
            problems.append(f"README.md: the command table lacks `felis {sub}`")
    for p in problems:
        print(p)
    print(f"check_docs: {len(pages(args.root))} pages, {len(commands)} commands, "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
