"""Batch work on dask.distributed: independent tasks in order-preserving batches (`Batch`, `BatchOptions`)."""

from brake_bench.batch.cluster import Batch, BatchOptions, add_batch_arguments, batch_options

__all__ = ['Batch', 'BatchOptions', 'add_batch_arguments', 'batch_options']
