#!/usr/bin/env python3
"""The command reference's synopses against the command line itself.

Usage: test_command_synopsis.py ATLAS_BENCH docs/commands.md [OTHER.md ...]

A synopsis line is a line of a ``` block that starts with `atlas-bench CMD` (CMD may be a command
with a subcommand, such as `judge plan`), with the indented lines after it. Fails (exit 1, one line
per finding) when
  * a synopsis of any file given names a command or an option that `atlas-bench CMD --help` does
    not list;
  * in the reference (the first file), an option `atlas-bench CMD --help` lists (other than
    -h/--help) appears in no synopsis of CMD, or a command or subcommand of `atlas-bench --help` has
    no synopsis. The other files (the README, the other docs) need not show every option.
"""

import os
import re
import subprocess
import sys

OPTION = re.compile(r"(?<![\w.-])(--?[A-Za-z][\w-]*)")
HELP_OPTION = re.compile(r"^\s+((?:-\w,)?--[\w-]+|-\w)\b")


def help_text(binary, words):
    """`atlas-bench WORDS --help`, stdout."""
    return subprocess.run([binary, *words, "--help"], capture_output=True, text=True, timeout=60).stdout


def section(text, title):
    """The indented lines under `title:` in CLI11's help, up to the next unindented line."""
    out, inside = [], False
    for line in text.splitlines():
        if line.rstrip() == title + ":":
            inside = True
        elif inside and line and not line[0].isspace():
            break
        elif inside:
            out.append(line)
    return out


def subcommands(text):
    """The subcommand names of a help text."""
    return [line.split()[0] for line in section(text, "Subcommands") if re.match(r"^  \S", line)]


def help_options(text):
    """Each option of a help text as the set of its names ({"-j", "--jobs"}), -h/--help left out."""
    out = []
    for line in section(text, "Options"):
        m = HELP_OPTION.match(line)
        if m and m.group(1) not in ("-h,--help", "--help"):
            out.append(set(m.group(1).split(",")))
    return out


def doc_synopses(doc):
    """(line number, text) of each synopsis in a Markdown file's ``` blocks, continuation lines joined."""
    out, in_block = [], False
    lines = open(doc, encoding="utf-8").read().splitlines()
    for i, line in enumerate(lines):
        if line.startswith("```"):
            in_block = not in_block
            continue
        # `atlas-bench report: wrote ...` is the program's output, not a synopsis.
        if in_block and re.match(r"atlas-bench [a-z][\w-]*(\s|$)", line):
            text, j = line, i + 1
            while j < len(lines) and lines[j][:1].isspace() and lines[j].strip() and not lines[j].startswith("```"):
                text += " " + lines[j].strip()
                j += 1
            out.append((i + 1, text))
    return out


def commands_of(text):
    """The atlas-bench invocations of one synopsis line: comments cut, split at &&, quotes removed."""
    text = re.sub(r"\s#.*$", "", text)
    text = re.sub(r"'[^']*'|\"[^\"]*\"", "ARG", text)
    return [part.strip() for part in text.split("&&") if part.strip().startswith("atlas-bench ")]


def main():
    if len(sys.argv) < 3:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    binary, reference, others = sys.argv[1], sys.argv[2], sys.argv[3:]
    top = help_text(binary, [])
    paths = []  # every command path: ["evaluate"], ["judge", "plan"], ...
    for cmd in subcommands(top):
        subs = subcommands(help_text(binary, [cmd]))
        paths += [[cmd, s] for s in subs] if subs else [[cmd]]
    options = {" ".join(p): help_options(help_text(binary, p)) for p in paths}
    if not options:
        print(f"FAIL: {binary} --help lists no commands")
        return 1

    failures = []
    named = {name: set() for name in options}  # options each command's synopses in the reference name
    for doc in [reference] + others:
        failures += check_doc(doc, options, named if doc == reference else None)
    ref = shown(reference)
    for name, opts in sorted(options.items()):
        if not named[name]:
            failures.append(f"{ref}: no synopsis of `atlas-bench {name}` (a ``` line starting with it)")
            continue
        for names in opts:
            if not names & named[name]:
                failures.append(f"{ref}: the synopses of `atlas-bench {name}` omit {'/'.join(sorted(names))}")
    for f in failures:
        print("FAIL " + f)
    print(f"{len(options)} commands, {sum(len(o) for o in options.values())} options, {1 + len(others)} files; "
          f"{len(failures)} findings")
    return 1 if failures else 0


def shown(path):
    """A file's name as findings give it: docs/NAME.md for the docs, else the file name."""
    parts = os.path.normpath(path).split(os.sep)
    return "/".join(parts[-2:]) if len(parts) > 1 and parts[-2] == "docs" else parts[-1]


def check_doc(doc, options, named):
    """Findings for one file's synopses; records the options they name into `named` when given."""
    failures, where = [], shown(doc)
    for number, line in doc_synopses(doc):
        for invocation in commands_of(line):
            words = invocation.split()[1:]
            if " ".join(words[:2]) in options:
                name, rest = " ".join(words[:2]), words[2:]
            elif words[:1] and words[0] in options:
                name, rest = words[0], words[1:]
            else:
                failures.append(f"{where}:{number}: `{' '.join(invocation.split()[:3])}` is not a command of "
                                "atlas-bench --help")
                continue
            known = set().union(*options[name])
            for opt in OPTION.findall(" ".join(rest)):
                opt = opt.split("=", 1)[0]
                if opt not in known:
                    failures.append(f"{where}:{number}: `atlas-bench {name}` has no option {opt}")
                if named is not None:
                    named[name].add(opt)
            if named is not None:
                named[name].add("")  # the command has a synopsis
    return failures


if __name__ == "__main__":
    sys.exit(main())
