"""atlas_bench.run writes the store `atlas-bench run` writes; Store reads it back as the reports
do (rows as dicts, to_pandas), and refuses a store whose item breaks the schema, naming the file."""
import json
import os
import subprocess
import sys

import pytest

import atlas_bench
from conftest import ROOT, cli

sys.path.insert(0, str(ROOT / "tests" / "harness" / "run"))
from store_fixture import write_suite  # noqa: E402

COMPARE = ROOT / "tests" / "harness" / "run" / "compare_stores.py"
CONFIG = {"iterations": 30, "restarts": []}


@pytest.fixture(scope="module")
def stores(tmp_path_factory):
    """The same suite run from Python and from the command line."""
    tmp = tmp_path_factory.mktemp("stores")
    suite = write_suite(str(tmp / "suite"), methods=["baseline", "atlas3d"], metrics=["static", "trd"])
    events = []
    py = atlas_bench.run(suite, tmp / "py", configs={"atlas3d": CONFIG}, threads=2, progress=events.append)
    config = tmp / "atlas3d.json"
    config.write_text(json.dumps(CONFIG))
    cli("run", suite, "--out", tmp / "cli", "--config", f"atlas3d={config}", "-j", "2", "-q")
    return suite, tmp, py, events


def test_run_writes_the_commands_store(stores):
    suite, tmp, py, events = stores
    r = subprocess.run([sys.executable, str(COMPARE), str(tmp / "py"), str(tmp / "cli")], capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert py.summary["rows"] == 6 and py.summary["computed"] == 6 and py.summary["failed"] == 0
    kinds = [e["kind"] for e in events]
    assert kinds.count("started") == 6 and kinds.count("computed") == 6
    assert events[-1]["finished"] == events[-1]["total"] == 6


def test_a_second_run_takes_every_row_from_the_store(stores):
    suite, tmp, _, _ = stores
    again = atlas_bench.run(suite, tmp / "py", configs={"atlas3d": CONFIG}, progress=False)
    assert again.summary["cached"] == 6 and again.summary["computed"] == 0


def test_store_rows_are_the_item_records(stores):
    _, tmp, py, _ = stores
    store = atlas_bench.Store(tmp / "cli")
    assert len(store) == 6 and store.run["suite"]["name"] == "small"
    for row in store:
        path = tmp / "cli" / "items" / row["source"] / row["method"] / (row["id"] + ".json")
        assert row == json.loads(path.read_text())
    assert [r["method"] for r in store.where(id="leaning")] == ["atlas3d", "baseline"]
    frame = store.to_pandas()
    assert len(frame) == 6 and {"id", "method", "trd", "refine.stop_reason"} <= set(frame.columns)


def test_a_store_that_breaks_the_schema_is_refused(stores):
    _, tmp, _, _ = stores
    item = tmp / "py" / "items" / "given" / "baseline" / "pillar.json"
    record = json.loads(item.read_text())
    record["trd"] = "tall"
    item.write_text(json.dumps(record))
    with pytest.raises(ValueError, match=f"{item}.*trd"):
        atlas_bench.Store(tmp / "py")
    with pytest.raises(ValueError, match="run.json: cannot open"):
        atlas_bench.Store(tmp / "nowhere")


def test_bad_run_arguments_are_value_errors(stores):
    suite, tmp, _, _ = stores
    with pytest.raises(ValueError, match="unknown method"):
        atlas_bench.run(suite, tmp / "bad", methods=["nope"], progress=False)
    with pytest.raises(ValueError, match="shard"):
        atlas_bench.run(suite, tmp / "bad", shard="3/2", progress=False)
    assert not os.path.exists(tmp / "bad" / "items")
