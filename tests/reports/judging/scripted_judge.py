"""A judge for the tests: reads a bundle on stdin and answers per criterion, or misbehaves.

    scripted_judge.py MODE [STATE_DIR]

good       prefers atlas3d on every criterion, except a tie on "overall" for the prompt "squat"
slow       good, after 0.4 s
malformed  prints something that is not JSON
badbytes   prints bytes that are not UTF-8
partial    leaves out the last criterion
badwinner  answers "both"
nonzero    answers well, then exits with status 3
timeout    sleeps for a minute
flaky      fails (status 4) the first time it sees the prompt "pillar" (remembered in STATE_DIR), good after
"""
import json
import os
import sys
import time


def answers(bundle):
    out = []
    for c in bundle["criteria"]:
        if c["id"] == "overall" and bundle["prompt_id"] == "squat":
            w = "tie"
        else:
            w = "left" if bundle["left"].endswith("/atlas3d") else "right"
        out.append({"criterion": c["id"], "winner": w})
    return out


def main():
    mode = sys.argv[1]
    bundle = json.loads(sys.stdin.read())
    assert os.path.isfile(bundle["image_path"]), bundle["image_path"]
    if mode == "timeout":
        time.sleep(60)
    if mode == "slow":
        time.sleep(0.4)
    if mode == "malformed":
        print("I think the left one is nicer")
        return 0
    if mode == "badbytes":
        sys.stdout.buffer.write(b"\xff\xfe left \xc3\n")
        return 0
    if mode == "flaky" and bundle["prompt_id"] == "pillar":
        marker = os.path.join(sys.argv[2], "pillar-seen")
        if not os.path.exists(marker):
            open(marker, "w").close()
            print("rate limited", file=sys.stderr)
            return 4
    a = answers(bundle)
    if mode == "partial":
        a = a[:-1]
    if mode == "badwinner":
        a[0]["winner"] = "both"
    for x in a:
        print(json.dumps(x))
    return 3 if mode == "nonzero" else 0


if __name__ == "__main__":
    sys.exit(main())
