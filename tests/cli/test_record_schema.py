"""Records that do not lie: `atlas-bench evaluate` on every mesh of CGAL's sample data (the
corpus archive, 143 files of every kind: closed, open, flat, broken) and each record checked against
results/schema/record.schema.json. An error record must carry null in every metric field, so that a
script that forgets to look at `error` cannot count it as standing.

Usage: test_record_schema.py --atlas-bench BIN --meshes DIR --schema FILE
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

import jsonschema


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--atlas-bench", required=True)
    ap.add_argument("--meshes", required=True)
    ap.add_argument("--schema", required=True)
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
    failures = []
    errors = [r for r in records if r.get("error") is not None]
    for r in records:
        for problem in validator.iter_errors(r):
            failures.append(f"{r.get('id')}: {problem.message} (at {'/'.join(map(str, problem.absolute_path))})")
    lying = [r["id"] for r in errors if r.get("error_kind") == "error" and r.get("standable_static") is not None]
    print(f"# Record schema\n\n- files: {len(files)}, records: {len(records)}, error records: {len(errors)}, "
          f"of which integration_unstable: {sum(1 for r in errors if r.get('error_kind') == 'integration_unstable')}\n"
          f"- error records with a static verdict: {len(lying)}\n- schema violations: {len(failures)}")
    for line in failures[:30]:
        print("  " + line)
    if len(records) != len(files):
        failures.append(f"{len(files)} files gave {len(records)} records")
    if not errors:
        failures.append("no error record: the check would not see a lying one")
    return 1 if failures or lying else 0


if __name__ == "__main__":
    sys.exit(main())
