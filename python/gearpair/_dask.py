"""The study's realisations and the sweep's tasks as ``dask.distributed`` tasks.

``gearpair.study(client=...)`` hands each batch of realisations to a
``Submitter`` as tasks of up to four realisations each (``run_task`` on the
task bytes the study made; the worker runs them together in vector lanes,
each bitwise its run alone), results gathered in the order of the batch;
the progress counts realisations, as the local study's does.
``gearpair.dataset(client=...)`` runs one task per partition (``run_all``),
each writing its own Parquet file. ``gearpair.sweep(client=...)`` hands it
every task of the sweep at once (a directed leg or an independent speed of
one realisation), the realisations of each leg or speed batched (up to
four to a Dask task, run side by side in vector lanes on the worker,
bitwise as one by one); progress counts the sweep's tasks, not the Dask
tasks. A task is a pure function of its bytes, so Dask may run it again
(after a worker died) and get the same result; each batch's results are
read once, in its order, so nothing is counted twice.
"""
from __future__ import annotations

import asyncio

from . import _native


def run_task(task: bytes) -> bytes:
    """Runs a study's task (up to four realisations) or a sweep's (one task or a batch) from its bytes (on a Dask worker)."""
    return _native.run_task(task)


class Submitter:
    """submit(label, tasks, cancelled) -> outcomes for ``gearpair._native.study``
    and ``gearpair._native.sweep``; `progress` is None or a callable
    progress(label, done, total), called for each realisation of a study or
    task of a sweep a Dask task carries (``_native.tasks_in``: up to four)
    as it finishes."""

    def __init__(self, client, progress=None):
        from distributed import Client

        if not isinstance(client, Client):
            raise TypeError(f"client takes a dask.distributed.Client, not {type(client).__name__} {client!r}")
        self.client = client
        self.progress = progress

    def threads(self):
        """The worker threads of the cluster now (at least 1): the study and
        the sweep cut their batches into enough Dask tasks to keep them busy."""
        return max(1, sum(self.client.nthreads().values()))

    def __call__(self, label, tasks, cancelled=lambda: False):
        """Runs `tasks` on the cluster and returns their outcomes in order;
        every 0.05 s it asks `cancelled()` (set by Ctrl-C in the calling
        thread) and, when true, cancels the futures and raises
        KeyboardInterrupt."""
        from distributed import wait

        futures = self.client.map(run_task, tasks, pure=True)
        try:
            carried = {f.key: _native.tasks_in(t) for f, t in zip(futures, tasks)}
            pending, done, total = set(futures), 0, sum(carried.values())
            while pending:
                if cancelled():
                    raise KeyboardInterrupt("gearpair: cancelled")
                try:
                    finished, pending = wait(pending, timeout=0.05, return_when="FIRST_COMPLETED")
                except (TimeoutError, asyncio.TimeoutError):
                    continue
                for f in finished if self.progress is not None else ():
                    for _ in range(carried[f.key]):
                        done += 1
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
