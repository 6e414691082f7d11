"""Batches of independent tasks on dask.distributed, with results in input order whatever the worker count.

Three ways to run: one worker (this process, no cluster: the one-process run), a LocalCluster of worker
processes bound to 127.0.0.1 with the dashboard off (the default: one worker per core), or an existing cluster
by its scheduler address. A task is a module-level function of one item (cloudpickle ships it to the workers).
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace
from types import TracebackType
from typing import Any, TypeVar

from brake_bench.errors import BenchError

T = TypeVar('T')
R = TypeVar('R')

LOOPBACK = '127.0.0.1'
CONNECT_TIMEOUT_S = 30.0

LOCAL_CLUSTER_CONFIG: dict[str, Any] = {
    # The HTTP servers (no dashboard, no routes) listen on loopback at a free port, never 8787.
    'distributed.scheduler.http.routes': [],
    'distributed.worker.http.routes': [],
    # Dask's nanny sets MALLOC_TRIM_THRESHOLD_=65536 in its workers: glibc then hands freed memory back to the
    # OS after every large temporary, and an STFT-heavy task costs 1.7x the CPU it costs in this process
    # (measured: 0.23 vs 0.13 s per 30 s recording). Unset, the workers allocate as this process does.
    'distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_': None,
    # Forked, a worker starts with what this process has imported (numpy, scipy, the detector, the CEA engine):
    # spawned, each re-imports it and the start-up took 2.2 s of a 12.7 s analysis of 100 recordings (measured
    # 0.3 s forked). The batch commands run no ROS in this process, so nothing forked holds a DDS participant.
    'distributed.worker.multiprocessing-method': (
        'fork' if 'fork' in multiprocessing.get_all_start_methods() else 'spawn'
    ),
}


@dataclass(frozen=True)
class BatchOptions:
    """Where a batch runs: `workers` local processes (None: one per core), or the cluster at `scheduler`."""

    workers: int | None = None
    scheduler: str | None = None
    connect_timeout_s: float = CONNECT_TIMEOUT_S

    def __post_init__(self) -> None:
        if self.workers is not None and self.workers < 1:
            msg = f'--workers {self.workers}: the number of workers must be >= 1'
            raise BenchError(msg)

    @property
    def local_workers(self) -> int:
        """Worker processes of a local run (the machine's cores when not given)."""
        return self.workers if self.workers is not None else max(1, os.cpu_count() or 1)

    @property
    def in_process(self) -> bool:
        """True when the batch runs in this process (one local worker, no scheduler)."""
        return self.scheduler is None and self.local_workers == 1

    def for_tasks(self, n: int) -> BatchOptions:
        """The options for n tasks: no more local workers than tasks (one task runs in this process)."""
        if self.scheduler is not None or n >= self.local_workers:
            return self
        return replace(self, workers=max(1, n))

    def describe(self) -> str:
        """Where the batch runs, for the log line."""
        if self.scheduler is not None:
            return f'Dask cluster at {self.scheduler}'
        if self.in_process:
            return 'this process'
        return f'local Dask cluster of {self.local_workers} worker processes'


def add_batch_arguments(parser: argparse.ArgumentParser, default_workers: int | None = None) -> None:
    """The batch options every batch command shares: --workers and --scheduler (default: one worker per core)."""
    default = 'one per core' if default_workers is None else str(default_workers)
    parser.add_argument(
        '--workers',
        type=int,
        default=default_workers,
        metavar='N',
        help=f'worker processes of the local Dask cluster (default: {default}; 1: in this process, no cluster)',
    )
    parser.add_argument(
        '--scheduler',
        default=None,
        metavar='ADDRESS',
        help='run the tasks on an existing Dask cluster, e.g. tcp://10.0.0.5:8786 (instead of a local one)',
    )


def batch_options(args: argparse.Namespace) -> BatchOptions:
    """BatchOptions from parsed --workers / --scheduler."""
    return BatchOptions(workers=getattr(args, 'workers', None), scheduler=getattr(args, 'scheduler', None))


class Batch:
    """A context in which `map` runs tasks where the options say; the cluster lives as long as the context."""

    def __init__(self, options: BatchOptions | None = None) -> None:
        self.options = options or BatchOptions()
        self._cluster: Any = None
        self._client: Any = None

    def __enter__(self) -> Batch:
        if self.options.in_process:
            return self
        import dask
        from dask.distributed import Client, LocalCluster

        try:
            if self.options.scheduler is not None:
                self._client = Client(
                    self.options.scheduler, timeout=self.options.connect_timeout_s, set_as_default=False
                )
            else:
                with dask.config.set(LOCAL_CLUSTER_CONFIG):
                    self._cluster = LocalCluster(
                        n_workers=self.options.local_workers,
                        threads_per_worker=1,
                        processes=True,
                        host=LOOPBACK,
                        dashboard_address=None,
                        worker_dashboard_address=None,
                        scheduler_kwargs={'dashboard_address': f'{LOOPBACK}:0'},
                    )
                self._client = Client(self._cluster, set_as_default=False)
        except (OSError, TimeoutError, ValueError) as exc:
            self.close()
            msg = f'cannot start the {self.options.describe()}: {exc}'
            raise BenchError(msg) from exc
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None, tb: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        """Disconnect, and stop the local cluster if this batch started one."""
        if self._client is not None:
            self._client.close()
            self._client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    @property
    def n_workers(self) -> int:
        """The workers tasks run on (1 in process)."""
        if self._client is None:
            return 1
        return max(1, len(self._client.scheduler_info()['workers']))

    @property
    def addresses(self) -> list[str]:
        """The scheduler's and the workers' addresses (empty in process)."""
        if self._client is None:
            return []
        info = self._client.scheduler_info()
        return [info['address'], *info['workers']]

    def map(
        self,
        task: Callable[[T], R],
        items: Sequence[T],
        on_result: Callable[[int, R], None] | None = None,
    ) -> list[R]:
        """task(item) for every item; the results in the items' order, on_result(index, result) as each ends.

        A task that raises stops the batch and the exception reaches the caller (the other tasks are cancelled).
        """
        results: list[Any] = [None] * len(items)
        if self._client is None:
            for i, item in enumerate(items):
                results[i] = task(item)
                if on_result is not None:
                    on_result(i, results[i])
            return results
        from dask.distributed import as_completed

        futures = self._client.map(task, list(items), pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        try:
            for future in as_completed(futures, loop=self._client.loop):
                i = index[future.key]
                results[i] = future.result()
                future.release()
                if on_result is not None:
                    on_result(i, results[i])
        finally:
            self._client.cancel([f for f in futures if not f.done()])
        return results

    def map_stream(self, task: Callable[[T], R], items: Iterable[T]) -> list[R]:
        """task(item) for items made one by one (e.g. rendered): each is sent as it comes, results in order.

        The caller's loop making the next item runs while the workers work on the last ones; in process,
        each item's task runs as soon as it is made.
        """
        if self._client is None:
            return [task(item) for item in items]
        futures = [self._client.submit(task, item, pure=False) for item in items]
        try:
            return list(self._client.gather(futures))
        finally:
            self._client.cancel([f for f in futures if not f.done()])
