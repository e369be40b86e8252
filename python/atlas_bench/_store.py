"""A results store of `atlas-bench run` read back as rows, and the run itself."""
import json
import os
from typing import Callable, Dict, Iterator, List, Optional, Sequence, Union

from . import _atlas_bench as _core
from ._arguments import threads_of

PathLike = Union[str, "os.PathLike[str]"]


class Store:
    """The rows of a results store (STORE/items/<source>/<method>/<id>.json), each its whole item
    record as a dict, after the checks `atlas-bench report` makes: every item against the record
    schema (results/schema/) and computed under run.json's configuration. A store summary file
    (`report --summary`) reads too, its rows holding the fields it keeps.

    Attributes: path; run (run.json as a dict); elo (judging/elo.json, or None); rows (list of
    dicts, sorted by source, method and id); summary (the totals of the run() that wrote it, or None).
    Raises ValueError naming the file and the field of a store that does not read.
    """

    def __init__(self, path: PathLike):
        self.path = os.fspath(path)
        doc = json.loads(_core.read_store(os.fsencode(path)))
        self.run: dict = doc["run"]
        self.elo: Optional[dict] = doc["elo"]
        self.rows: List[dict] = doc["rows"]
        self.summary: Optional[dict] = None

    def __len__(self) -> int:
        return len(self.rows)

    def __iter__(self) -> Iterator[dict]:
        return iter(self.rows)

    def where(self, **fields) -> List[dict]:
        """The rows whose fields equal the given values, e.g. where(method="atlas3d", source="given")."""
        return [r for r in self.rows if all(r.get(k) == v for k, v in fields.items())]

    def to_pandas(self):
        """The rows as a pandas DataFrame, nested fields flattened with dots ("perturbation.success_rate");
        needs pandas (pip install .[pandas])."""
        try:
            import pandas
        except ImportError as e:
            raise ImportError("Store.to_pandas needs pandas: pip install pandas") from e
        return pandas.json_normalize(self.rows)

    def __repr__(self) -> str:
        return f"Store({self.path!r}, {len(self.rows)} rows)"


def run(suite: PathLike, out: PathLike, *, methods: Optional[Sequence[str]] = None,
        metrics: Optional[Sequence[str]] = None, configs: Optional[Dict[str, Union[dict, PathLike]]] = None,
        metric_params: Optional[dict] = None, profile: str = "atlas3d", platform: str = "plane",
        contacts: str = "auto", shard: str = "1/1", force: bool = False, any_profile: bool = False,
        dso_engine: Optional[str] = None, success_rule: Optional[str] = None, corpus_dir: Optional[PathLike] = None,
        threads: Optional[int] = None, progress: Union[bool, Callable[[dict], None]] = True) -> Store:
    """Runs the benchmark as `atlas-bench run SUITE --out OUT` does and returns the store.

    suite: a suite file (e.g. prompts/figurines.json); its methods, metrics and metric_params are
        used unless given here. methods: e.g. ["baseline", "atlas3d"]. metrics: of static, trd,
        perturbation, dso, render, clip. configs: per method a config dict or a JSON file.
    metric_params: {metric: {parameter: value}}, replacing the suite's per metric.
    shard: "K/N", the deterministic part of the rows this process takes. force: recompute every row.
    corpus_dir: where a suite's corpus paths resolve (default: the set-up cache).
    progress: True prints the command's progress lines on stderr; a callable is given each row's
        event {kind, source, method, id, finished, total, seconds, error}; False is quiet.
        Ctrl-C stops the run between rows (the store keeps every finished row).

    Rows already in the store with the same key are not recomputed, so the same call resumes an
    interrupted run. The returned Store's `summary` has the run's totals (computed, cached, failed).
    """
    configs = configs or {}
    config_files = [f"{m}={os.fspath(c)}" for m, c in configs.items() if not isinstance(c, dict)]
    inline = {m: c for m, c in configs.items() if isinstance(c, dict)}
    options = {"methods": list(methods) if methods else None, "metrics": list(metrics) if metrics else None,
               "config_files": config_files, "configs": inline or None,
               "metric_params": json.dumps(metric_params) if metric_params is not None else None,
               "profile": profile, "platform": platform, "contacts": contacts, "shard": shard, "force": bool(force),
               "any_profile": bool(any_profile), "dso_engine": dso_engine, "success_rule": success_rule,
               "corpus_dir": None if corpus_dir is None else os.fspath(corpus_dir)}
    options = json.dumps({k: v for k, v in options.items() if v is not None})
    summary = json.loads(_core.run(os.fsencode(suite), os.fsencode(out), options, threads_of(threads), progress))
    store = Store(out)
    store.summary = summary
    return store
