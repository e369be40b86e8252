#!/usr/bin/env python3
"""Holds the line on the project's protocol document, docs/protocol.md.

Usage: test_protocol_refs.py ROOT

Fails (exit 1, one line per finding) when a file of the repository
  * cites the old, unpublished notes: "SPEC §N", "SPEC.md" or "SPEC section N"; or
  * cites "docs/protocol.md §N" (also "§N.M", and lists such as "§2.2, §2.6" or "§2 and §3")
    for a section that is not a numbered heading of docs/protocol.md ("## N. Title" or
    "### N.M Title").
The files are those git knows: tracked ones, plus untracked ones that .gitignore does not exclude,
so a new file is checked before it is committed.
"""

import os
import re
import subprocess
import sys

DOC = "docs/protocol.md"
THIS = "tests/docs/test_protocol_refs.py"

# Written so this file does not match itself.
OLD_CITATION = re.compile("SPEC" + r"(?:\s*§|\.md\b|\s+sections?\b)")
# "docs/protocol.md" followed by one or more section numbers: §3, §3.1, "§2.2, §2.6", "§2 and §3".
CITATION = re.compile(re.escape(DOC) + r"((?:\s*(?:,|;|and|or)?\s*§\s*\d+(?:\.\d+)*)+)")
NUMBER = re.compile(r"§\s*(\d+(?:\.\d+)*)")
HEADING = re.compile(r"^#{2,4}\s+(\d+(?:\.\d+)*)\.?\s+\S")


def git_files(root):
    """Tracked files and untracked, not ignored ones, relative to root."""
    out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
                         check=True, capture_output=True).stdout
    return sorted({p for p in out.decode("utf-8", "surrogateescape").split("\0") if p})


def read_text(path):
    """The file's text, or None for a binary, unreadable or missing (deleted, still tracked) file."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None
    if b"\0" in data:
        return None
    return data.decode("utf-8", "replace")


def sections(doc_text):
    """The section numbers of the doc's numbered headings (outside code fences)."""
    found, fenced = set(), False
    for line in doc_text.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        m = None if fenced else HEADING.match(line)
        if m:
            found.add(m.group(1))
    return found


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    root = sys.argv[1]
    doc_text = read_text(os.path.join(root, DOC))
    if doc_text is None:
        print(f"protocol_refs: {DOC} is missing")
        return 1
    known = sections(doc_text)
    if not known:
        print(f"protocol_refs: {DOC} has no numbered section headings")
        return 1
    problems, citations, files = [], 0, 0
    for rel in git_files(root):
        if rel == THIS:
            continue
        text = read_text(os.path.join(root, rel))
        if text is None:
            continue
        files += 1
        for lineno, line in enumerate(text.splitlines(), 1):
            for m in OLD_CITATION.finditer(line):
                problems.append(f"{rel}:{lineno}: cites the unpublished notes ('{m.group(0)}'); cite {DOC} §N")
            for m in CITATION.finditer(line):
                for n in NUMBER.findall(m.group(1)):
                    citations += 1
                    if n not in known:
                        problems.append(f"{rel}:{lineno}: cites {DOC} §{n}, which has no heading there")
    for p in problems:
        print(p)
    print(f"protocol_refs: {files} files, {citations} citations of {DOC} ({len(known)} sections), "
          f"{len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
