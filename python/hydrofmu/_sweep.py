"""Parameter sweeps from Python: :func:`sweep` on local threads or on a Dask cluster.

The grid, every point's case and every run's statistics come from the same Rust code as
``hydrofmu sweep`` (``host/src/sweep.rs``: ``grid::parse_vary``, ``grid::set`` and the case
parser, ``run_stats``), through ``hydrofmu._core.SweepGrid``, so the table equals the command's
``<case>_sweep.csv`` bit for bit, whether the runs go to a thread pool or to Dask workers.
"""

from __future__ import annotations

import os
import uuid
import warnings
from collections.abc import Iterable, Mapping
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path
from typing import Any

import pandas as pd

from . import _core
from ._case import Case

#: Seconds skipped after the wave ramp before the statistics when ``transient`` is not given
#: (the command's ``--transient`` default, host/src/sweep/stats.rs).
DEFAULT_TRANSIENT = 50.0


def sweep(
    case: Case | str | os.PathLike[str],
    grid: Mapping[str, Any],
    stats: Iterable[str] | str,
    *,
    transient: float = DEFAULT_TRANSIENT,
    client: Any = None,
    retries: int = 2,
    jobs: int | None = None,
) -> pd.DataFrame:
    """Runs ``case`` over the product of the ``grid`` values, as ``hydrofmu sweep`` does.

    ``case``: a :class:`Case` or the path of a case file. ``grid``: dotted case-file keys
    (``"waves.period"``, ``"ptos.0.damping"``, ``"bodies.1.mass"``) mapped to a list of values
    (floats, ints, strings, booleans; a NumPy array is taken as its list) or to a string in the
    command's ``--vary`` syntax: a range ``"start:stop:step"`` (stop included) or a list
    ``"1e5,2e5"``. The first key varies slowest. ``stats``: ``"COLUMN:STAT"`` strings
    (``"sphere.z:amplitude"``, ``"pto.power:mean"``; STAT one of mean, std, max, min,
    significant, amplitude, phase), taken over t ≥ the wave ramp + ``transient`` seconds.

    Every point's case is built and checked before anything runs: an unknown key, a range with
    a zero step, a value of the wrong type or an unknown statistic raise :class:`CaseError`
    with the command's message (naming the point and key at fault).

    Runs: with ``client=None``, on ``jobs`` threads (default: the cores this process may use),
    the GIL released; Ctrl-C stops every run at its next time step and raises
    KeyboardInterrupt. With a ``dask.distributed.Client`` (``jobs`` unused: the cluster's
    workers and their threads run the points, in parallel, the runs releasing the GIL), each
    point is a task (named
    ``hydrofmu-sweep-<id>-run<k>``) that a worker runs through ``hydrofmu`` from the point's
    case text (the files the case names must be at the same paths on the workers); a task that
    raises is retried ``retries`` times, one whose workers die is retried by Dask up to its
    ``distributed.scheduler.allowed-failures`` and then fails with ``KilledWorker``. Results are
    gathered as they arrive; a run that fails, locally or on the cluster, is a row whose
    ``status`` is its error (also issued as a warning), and the other rows are kept.

    Returns the tidy table, one row per run in grid order: ``run``, one column per grid key
    (the point's value), one per ``COLUMN:STAT`` (NaN where the run failed), ``status`` (``"ok"``
    or the error) and ``seconds`` (the run's wall time). :func:`write_sweep_csv` writes it as
    the command's CSV.
    """
    if not isinstance(case, Case):
        case = Case.from_toml(case)
    plan = _core.SweepGrid.prepare(case._loaded, _axes(grid), _stat_list(stats), float(transient))
    if client is None:
        results = _run_local(plan, jobs)
    else:
        results = _run_dask(plan, client, retries)
    return _table(plan, results)


def write_sweep_csv(table: pd.DataFrame, path: str | os.PathLike[str]) -> Path:
    """Writes a :func:`sweep` table as the command's ``<case>_sweep.csv`` (the same columns,
    statistics with 17 significant digits, seconds to the millisecond). The table must be a
    whole sweep's (``run`` = 0, 1, …). Returns ``path``."""
    Path(path).write_text(sweep_csv(table))
    return Path(path)


def sweep_csv(table: pd.DataFrame) -> str:
    """The text :func:`write_sweep_csv` writes."""
    cols = list(table.columns)
    if cols[:1] != ["run"] or cols[-2:] != ["status", "seconds"]:
        raise ValueError(
            "not a sweep table: expected the columns run, the grid keys, the COLUMN:STAT "
            f"statistics, status, seconds; got {cols}"
        )
    middle = cols[1:-2]
    keys = [c for c in middle if ":" not in c]
    stats = [c for c in middle if ":" in c]
    if middle != keys + stats:
        raise ValueError(f"not a sweep table: grid keys after statistics in {middle}")
    if list(table["run"]) != list(range(len(table))):
        raise ValueError(
            "the table's runs are not 0, 1, … in order (a part of a sweep's table?): the CSV "
            "numbers its rows; write a part with DataFrame.to_csv"
        )
    rows = []
    for rec in table.itertuples(index=False, name=None):
        values = [_plain(v) for v in rec[1 : 1 + len(keys)]]
        status, seconds = rec[-2], float(rec[-1])
        if status == "ok":
            rows.append((values, [float(x) for x in rec[1 + len(keys) : -2]], None, seconds))
        else:
            rows.append((values, None, str(status), seconds))
    return _core.sweep_csv(keys, stats, rows)


def run_point(text: str, path: str, stats: list[str], transient: float):
    """One point of a sweep, as a Dask worker runs it: the case ``text`` parsed as if read from
    ``path``, run in memory, its statistics taken. Returns (statistics or None, the run's error
    or None, wall seconds). A case that does not load here (a file it names missing on this
    worker) raises :class:`CaseError`, which Dask retries and then reports."""
    case = _core.LoadedCase.parse(text, path)
    return case.run_stats(stats, transient)


def _axes(grid: Mapping[str, Any]) -> list[tuple[str, Any]]:
    if not isinstance(grid, Mapping):
        raise _core.CaseError(
            f"grid: expected a mapping of case-file keys to values, not a {type(grid).__name__}"
        )
    out = []
    for key, values in grid.items():
        if not isinstance(key, str):
            raise _core.CaseError(f"grid: the key {key!r} is not a string")
        if not isinstance(values, (str, list, tuple)) and hasattr(values, "tolist"):
            values = values.tolist()  # a NumPy array
        if isinstance(values, range):
            values = list(values)
        out.append((key, values))
    return out


def _stat_list(stats: Iterable[str] | str) -> list[str]:
    if isinstance(stats, str):
        return [stats]
    out = list(stats)
    for s in out:
        if not isinstance(s, str):
            raise _core.CaseError(f"stats: {s!r} is not a \"COLUMN:STAT\" string")
    return out


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _run_local(plan: _core.SweepGrid, jobs: int | None) -> list[tuple]:
    n = len(plan)
    jobs = _cores() if jobs is None else int(jobs)
    if jobs < 1:
        raise ValueError(f"jobs={jobs}: expected at least 1 thread")
    stop = _core.StopFlag()
    results: list[tuple | None] = [None] * n
    pool = ThreadPoolExecutor(max_workers=min(jobs, n), thread_name_prefix="hydrofmu-sweep")
    try:
        futures = {pool.submit(plan.run, k, stop): k for k in range(n)}
        for f in as_completed(futures):
            results[futures[f]] = f.result()
    except BaseException:
        # Ctrl-C (or an error of the binding): the running runs stop at their next step
        stop.set()
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
    return results


def _run_dask(plan: _core.SweepGrid, client: Any, retries: int) -> list[tuple]:
    from dask.distributed import as_completed as dask_as_completed

    n = len(plan)
    token = uuid.uuid4().hex[:8]
    texts, paths = [], []
    for k in range(n):
        c = plan.case(k)
        texts.append(c.text)
        # absolute: a worker's current directory is not the caller's (the name stays the same)
        paths.append(os.path.abspath(c.path))
    # one map, not n submits: the scheduler then sees one group of n tasks and queues them
    # (root-ish tasks), so a worker holds only the tasks it runs when it dies
    futures = client.map(
        run_point,
        texts,
        paths,
        [plan.stats] * n,
        [plan.transient] * n,
        key=[f"hydrofmu-sweep-{token}-run{k}" for k in range(n)],
        retries=retries,
        pure=False,
    )
    index = {f.key: k for k, f in enumerate(futures)}
    results: list[tuple | None] = [None] * n
    try:
        for f in dask_as_completed(futures):
            k = index[f.key]
            try:
                results[k] = tuple(f.result())
            except Exception as e:  # the task's error after its retries, or KilledWorker
                results[k] = (None, f"{type(e).__name__}: {e}", float("nan"))
            f.release()
    except BaseException:
        client.cancel(futures)
        raise
    return results


def _table(plan: _core.SweepGrid, results: list[tuple]) -> pd.DataFrame:
    keys, stats = plan.keys, plan.stats
    n = len(plan)
    values = [plan.values(k) for k in range(n)]
    data: dict[str, Any] = {"run": list(range(n))}
    for j, key in enumerate(keys):
        column = [v[j] for v in values]
        # a column of one Python type gets its dtype; a mixed one (1 and 1.5) stays objects,
        # so that the CSV shows each value as the command does
        kinds = {type(v) for v in column}
        data[key] = pd.Series(column, dtype=None if len(kinds) == 1 else object)
    nan = float("nan")
    for i, s in enumerate(stats):
        data[s] = [r[0][i] if r[0] is not None else nan for r in results]
    data["status"] = ["ok" if r[0] is not None else r[1] for r in results]
    data["seconds"] = [float(r[2]) for r in results]
    table = pd.DataFrame(data)
    for k, r in enumerate(results):
        if r[0] is None:
            point = ", ".join(f"{key} = {v}" for key, v in zip(keys, values[k]))
            warnings.warn(f"run {k} ({point}) failed: {r[1]}", stacklevel=3)
    return table


def _plain(v: Any) -> Any:
    """A NumPy scalar as its Python value (pandas hands them out)."""
    return v.item() if hasattr(v, "item") and not isinstance(v, (list, dict, str)) else v
