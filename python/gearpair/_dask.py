"""The study's realisations and the sweep's tasks as ``dask.distributed`` tasks.

``gearpair.study(client=...)`` hands each batch of realisations to a
``Submitter`` as tasks of up to four realisations each (``run_task`` on the
task bytes the study made; the worker runs them together in vector lanes,
each bitwise its run alone), results gathered in the order of the batch;
the progress counts realisations, as the local study's does.
``gearpair.dataset(client=...)`` runs one task per partition (``run_all``),
each writing its own Parquet file. ``gearpair.sweep(client=...)`` hands it every task of the sweep at once (a
directed leg or an independent speed of one realisation). A task is a pure
function of its bytes, so Dask may run it again (after a worker died) and
get the same result; each batch's results are read once, in its order, so
nothing is counted twice.
"""
from __future__ import annotations

import asyncio

from . import _native


def run_task(task: bytes) -> bytes:
    """Runs one realisation or sweep task from its task bytes (on a Dask worker)."""
    return _native.run_task(task)


class Submitter:
    """submit(label, tasks, cancelled, sizes) -> outcomes for
    ``gearpair._native.study`` and ``gearpair._native.sweep``; `progress` is
    None or a callable progress(label, done, total), called as each task
    finishes, counting `sizes` (the study's realisations of each task; the
    sweep passes none: one per task)."""

    def __init__(self, client, progress=None):
        from distributed import Client

        if not isinstance(client, Client):
            raise TypeError(f"client takes a dask.distributed.Client, not {type(client).__name__} {client!r}")
        self.client = client
        self.progress = progress

    def __call__(self, label, tasks, cancelled=lambda: False, sizes=None):
        """Runs `tasks` on the cluster and returns their outcomes in order;
        every 0.05 s it asks `cancelled()` (set by Ctrl-C in the calling
        thread) and, when true, cancels the futures and raises
        KeyboardInterrupt. `sizes[i]` is what task i counts for in the
        progress (default 1 each)."""
        from distributed import wait

        sizes = [1] * len(tasks) if sizes is None else list(sizes)
        if len(sizes) != len(tasks):
            raise ValueError(f"sizes: one per task ({len(tasks)}), not {len(sizes)}")
        futures = self.client.map(run_task, tasks, pure=True)
        size = {f.key: n for f, n in zip(futures, sizes)}
        try:
            pending, done, total = set(futures), 0, sum(sizes)
            while pending:
                if cancelled():
                    raise KeyboardInterrupt("gearpair: cancelled")
                try:
                    finished, pending = wait(pending, timeout=0.05, return_when="FIRST_COMPLETED")
                except (TimeoutError, asyncio.TimeoutError):
                    continue
                for f in finished if self.progress is not None else ():
                    done += size[f.key]
                    self.progress(label, done, total)
            return self.client.gather(futures)
        except BaseException:
            self.client.cancel(futures)
            raise


def run_all(client, fn, args, progress=None, label="tasks"):
    """fn(*a) for each a of `args` as one Dask task each (not pure: each
    task writes a file), results in the order of `args`; progress(label,
    done, total) as each finishes."""
    from distributed import Client, as_completed

    if not isinstance(client, Client):
        raise TypeError(f"client takes a dask.distributed.Client, not {type(client).__name__} {client!r}")
    futures = client.map(fn, *zip(*args), pure=False) if args else []
    try:
        for done, _ in enumerate(as_completed(futures), start=1):
            if progress is not None:
                progress(label, done, len(futures))
        return client.gather(futures)
    except BaseException:
        client.cancel(futures)
        raise
