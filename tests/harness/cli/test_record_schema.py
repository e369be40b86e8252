"""Records that do not lie: `atlas-bench evaluate` on every mesh of CGAL's sample data (the
corpus archive, 143 files of every kind: closed, open, flat, broken) and each record checked against
results/schema/record.schema.json. An error record must carry null in every metric field, so that a
script that forgets to look at `error` cannot count it as standing. One list of keys: the record
keys of the command reference (docs/commands.md, the list after "The record keys, by part:"), the
schema's `required` and the keys of every actual record (named files, where `prompt` is null, and a
manifest's entries) must be the same set.

Usage: test_record_schema.py --atlas-bench BIN --meshes DIR --schema FILE --doc docs/commands.md
"""
import argparse
import json
import os
import re
import subprocess
import sys
import tempfile

import jsonschema

KEYS_MARKER = "The record keys, by part:"


def documented_record_keys(path):
    """The backquoted keys of the bullet list after KEYS_MARKER (`- part: `key`, `key`, ...`, wrapped
    lines indented)."""
    lines = open(path, encoding="utf-8").read().splitlines()
    start = next((i for i, line in enumerate(lines) if KEYS_MARKER in line), None)
    if start is None:
        return None
    keys, seen_list = [], False
    for line in lines[start + 1:]:
        if not line.strip() and not seen_list:
            continue  # the blank line before the list
        if line.startswith("- "):
            seen_list, line = True, line.split(":", 1)[1]
        elif not (seen_list and line.startswith("  ")):
            break
        keys += [k for k in re.findall(r"`([^`]+)`", line) if re.fullmatch(r"[a-z_]+", k)]
    return keys


def key_list_problems(doc_keys, schema, records, doc="the doc"):
    """Where the documented keys, the schema's required keys and each record's keys differ."""
    problems = []
    required = schema.get("required", [])
    if doc_keys is None:
        return [f"{doc} has no line with {KEYS_MARKER!r}"]
    for name, keys in [(doc, doc_keys), ("schema required", required)]:
        twice = sorted({k for k in keys if keys.count(k) > 1})
        if twice:
            problems.append(f"{name} lists {twice} twice")
    if set(doc_keys) != set(required):
        problems.append(f"{doc} and schema differ: {doc} only {sorted(set(doc_keys) - set(required))}, "
                        f"schema only {sorted(set(required) - set(doc_keys))}")
    missing_props = sorted(set(required) - set(schema.get("properties", {})))
    if missing_props:
        problems.append(f"required keys without a property description: {missing_props}")
    for r in records:
        if set(r) != set(required):
            problems.append(f"{r.get('id')}: record lacks {sorted(set(required) - set(r))}, "
                            f"has unlisted {sorted(set(r) - set(required))}")
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--atlas-bench", required=True)
    ap.add_argument("--meshes", required=True)
    ap.add_argument("--schema", required=True)
    ap.add_argument("--doc", required=True, help="the Markdown file that lists the record keys (docs/commands.md)")
    args = ap.parse_args()
    with open(args.schema, encoding="utf-8") as f:
        schema = json.load(f)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    files = sorted(os.path.join(args.meshes, n) for n in os.listdir(args.meshes)
                   if os.path.isfile(os.path.join(args.meshes, n)))
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "records.json")
        run = subprocess.run([args.atlas_bench, "evaluate", *files, "--no-dso", "--T", "0.5", "-q", "--json", out],
                             capture_output=True, text=True)
        if not os.path.exists(out):
            print(f"evaluate wrote no records (exit {run.returncode}): {run.stderr[-2000:]}")
            return 1
        with open(out, encoding="utf-8") as f:
            records = json.load(f)["meshes"]
        # A manifest's entries carry their prompt; one entry's mesh is missing, one names no path.
        suite = os.path.join(tmp, "suite.json")
        with open(suite, "w", encoding="utf-8") as f:
            json.dump({"meshes": [{"id": "first", "prompt": "a first shape", "path": os.path.basename(files[0])},
                                  {"id": "missing", "prompt": "a missing shape", "path": "no-such-mesh.off"},
                                  {"id": "pathless", "prompt": "an entry without a path"}]}, f)
        manifest_out = os.path.join(tmp, "manifest.json")
        subprocess.run([args.atlas_bench, "evaluate", "--manifest", suite, "--corpus-dir", args.meshes, "--no-dso",
                        "--T", "0.5", "-q", "--json", manifest_out], capture_output=True, text=True)
        manifest_records = []
        if os.path.exists(manifest_out):
            with open(manifest_out, encoding="utf-8") as f:
                manifest_records = json.load(f)["meshes"]
    failures = []
    doc = os.path.basename(args.doc)
    key_problems = key_list_problems(documented_record_keys(args.doc), schema, records + manifest_records, doc)
    if any(r.get("prompt", "") is not None for r in records):
        key_problems.append("a named file's record must carry prompt: null")
    prompts = [r.get("prompt") for r in manifest_records]
    if prompts != ["a first shape", "a missing shape", "an entry without a path"]:
        key_problems.append(f"manifest records' prompts: {prompts}")
    for r in manifest_records:
        for problem in validator.iter_errors(r):
            failures.append(f"{r.get('id')}: {problem.message} (at {'/'.join(map(str, problem.absolute_path))})")
    errors = [r for r in records if r.get("error") is not None]
    for r in records:
        for problem in validator.iter_errors(r):
            failures.append(f"{r.get('id')}: {problem.message} (at {'/'.join(map(str, problem.absolute_path))})")
    lying = [r["id"] for r in errors if r.get("error_kind") == "error" and r.get("standable_static") is not None]
    print(f"# Record schema\n\n- files: {len(files)}, records: {len(records)}, error records: {len(errors)}, "
          f"of which integration_unstable: {sum(1 for r in errors if r.get('error_kind') == 'integration_unstable')}\n"
          f"- error records with a static verdict: {len(lying)}\n- schema violations: {len(failures)}\n"
          f"- {doc}, schema and record key lists: {'the same' if not key_problems else 'differ'} "
          f"({len(schema.get('required', []))} keys; {len(manifest_records)} manifest records)")
    for line in failures[:30] + key_problems[:30]:
        print("  " + line)
    failures += key_problems
    if len(records) != len(files):
        failures.append(f"{len(files)} files gave {len(records)} records")
    if not errors:
        failures.append("no error record: the check would not see a lying one")
    return 1 if failures or lying else 0


if __name__ == "__main__":
    sys.exit(main())
