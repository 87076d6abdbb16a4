#!/usr/bin/python3
"""Runs docs/tutorial.md as a user would, and fails where the page says something cablefit
does not print (issue 15: "every step's command and output").

The page is read top to bottom, in a fresh working directory that holds a `data` link to the
repository's data/ and has `cablefit` first on PATH:
- `<!-- file: NAME -->` before a fenced block: the block is written to NAME;
- a ```console block: each `$ COMMAND` line is run with bash; the lines after it, up to the
  next `$`, are what it must print. Each expected line must appear in the command's stdout
  or stderr, in that stream's order (the two are separate pipes, so their interleaving is
  not checked). A `...` line allows lines the page leaves out; without one, every printed
  line must be on the page. A command must exit 0;
- `<!-- excerpt of: NAME -->` before a fenced block: every non-empty line of the block must
  be a line of NAME, in order (NAME as the commands so far left it).
Before comparing, a fit's wall time ("in 4 iterations, 0.21 s") is masked: it is the only
number a run on another machine may print differently.

Usage: tutorial_check.py --cablefit BIN --source DIR [--keep DIR]
"""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile

FENCE = re.compile(r"^```(\w*)\s*$")
DIRECTIVE = re.compile(r"^<!--\s*(file|excerpt of):\s*(\S+)\s*-->\s*$")
WALL_TIME = re.compile(r"(\d+ iterations?), [0-9.]+ s\b")


def normalise(line):
    return WALL_TIME.sub(r"\1, <wall time> s", line.rstrip())


def blocks(text):
    """Yields (directive, argument, language, lines, line number) for each fenced block."""
    lines = text.splitlines()
    pending = (None, None)
    i = 0
    while i < len(lines):
        d = DIRECTIVE.match(lines[i])
        if d:
            pending = (d.group(1), d.group(2))
            i += 1
            continue
        f = FENCE.match(lines[i])
        if f:
            start = i + 1
            j = start
            while j < len(lines) and lines[j].rstrip() != "```":
                j += 1
            yield pending[0], pending[1], f.group(1), lines[start:j], start + 1
            pending = (None, None)
            i = j + 1
            continue
        if lines[i].strip():
            pending = (None, None)
        i += 1


def match_output(expected, stdout, stderr):
    """The expected lines that the output lacks, in order; [] when all match."""
    streams = [[normalise(l) for l in stdout.splitlines()], [normalise(l) for l in stderr.splitlines()]]
    position = [0, 0]
    matched = 0
    problems = []
    elided = any(l.strip() == "..." for l in expected)
    for line in expected:
        if line.strip() == "...":
            continue
        want = normalise(line)
        for s, stream in enumerate(streams):
            try:
                k = stream.index(want, position[s])
            except ValueError:
                continue
            position[s] = k + 1
            matched += 1
            break
        else:
            problems.append(f"not printed (or not in order): {line!r}")
    printed = sum(1 for stream in streams for l in stream if l.strip())
    if not elided and not problems and matched != printed:
        extra = [l for stream in streams for l in stream if l.strip() and l not in [normalise(e) for e in expected]]
        problems.append(f"printed but not on the page (add them, or a '...' line): {extra[:5]!r}")
    return problems


def run(args):
    tutorial = os.path.join(args.source, "docs", "tutorial.md")
    with open(tutorial) as f:
        text = f.read()
    work = args.keep or tempfile.mkdtemp(prefix="cablefit_tutorial_")
    if args.keep:
        shutil.rmtree(work, ignore_errors=True)
        os.makedirs(work)
    os.symlink(os.path.join(args.source, "data"), os.path.join(work, "data"))
    bin_dir = os.path.join(work, ".bin")
    os.makedirs(bin_dir)
    os.symlink(os.path.abspath(args.cablefit), os.path.join(bin_dir, "cablefit"))
    env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ.get("PATH", ""))
    failures = []
    commands = 0
    for directive, name, language, lines, line_number in blocks(text):
        where = f"docs/tutorial.md:{line_number}"
        if directive == "file":
            with open(os.path.join(work, name), "w") as f:
                f.write("\n".join(lines) + "\n")
            continue
        if directive == "excerpt of":
            path = os.path.join(work, name)
            if not os.path.exists(path):
                failures.append(f"{where}: {name} does not exist at this step")
                continue
            with open(path) as f:
                have = [normalise(l) for l in f.read().splitlines()]
            k = 0
            for line in lines:
                if not line.strip():
                    continue
                try:
                    k = have.index(normalise(line), k) + 1
                except ValueError:
                    failures.append(f"{where}: not a line of {name} (or not in order): {line!r}")
            continue
        if language != "console":
            continue
        steps = []
        for line in lines:
            if line.startswith("$ "):
                steps.append((line[2:], []))
            elif steps:
                steps[-1][1].append(line)
        for command, expected in steps:
            commands += 1
            proc = subprocess.run(["bash", "-c", command], cwd=work, env=env, capture_output=True, text=True)
            if proc.returncode != 0:
                failures.append(f"{where}: `{command}` exited {proc.returncode}: {proc.stderr.strip()[:500]}")
                continue
            for problem in match_output(expected, proc.stdout, proc.stderr):
                failures.append(f"{where}: `{command}`: {problem}")
    if commands == 0:
        failures.append("docs/tutorial.md: no console commands found (the checker's parsing is broken)")
    for f in failures:
        print("FAIL", f)
    print(f"tutorial_check: {commands} commands, {len(failures)} failures; working directory {work}")
    if not args.keep and not failures:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failures else 0


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cablefit", required=True)
    parser.add_argument("--source", required=True)
    parser.add_argument("--keep", help="working directory to use and keep (emptied first)")
    sys.exit(run(parser.parse_args()))


if __name__ == "__main__":
    main()
