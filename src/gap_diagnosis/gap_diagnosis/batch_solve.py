"""Engine solves on a batch's workers: the distinct points of a fit handed over at once (`CachedSolver.prefetch`).

The eigen-solves are most of a large diagnosis's time (2,000 runs: 27,624 solves, 2-6 ms each) and independent;
the matching and the bootstrap stay in this process. Results are the engine's own numbers, so a diagnosis with
its solves on workers is the same as one in process.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from collections.abc import Callable

    from cea_predictor.conditions import OperatingConditions
    from gap_diagnosis.prediction import SolveFn, UnstableModes

CHUNKS_PER_WORKER = 4  # a few tasks per worker balance cheap and expensive (damped) solves
MIN_POINTS_PER_CHUNK = 16  # below, a task's overhead (about a millisecond) outweighs its solves


@dataclass(frozen=True)
class SolveChunk:
    """One task: a model and the (point, physics effects) it solves."""

    solve: SolveFn
    points: list[tuple[OperatingConditions, dict[str, float]]]


def solve_chunk(chunk: SolveChunk) -> list[UnstableModes | None]:
    """Solve every point of the chunk; None where the model refuses one (the caller then asks again and hears why)."""
    out: list[UnstableModes | None] = []
    for point, effects in chunk.points:
        try:
            out.append(chunk.solve(point, effects))
        except Exception:  # any refusal is raised again in the caller's process, which handles it
            out.append(None)
    return out


class BatchSolve:
    """A `SolveMany` over a batch's map (`brake_bench.batch.Batch.map`): the points dealt in turn into chunks.

    The core takes the plain map callable and the worker count, so it imports no Dask.
    """

    def __init__(
        self,
        map_chunks: Callable[[Callable[[SolveChunk], list[UnstableModes | None]], list[SolveChunk]], list[Any]],
        workers: int,
    ) -> None:
        self.map_chunks = map_chunks
        self.workers = max(1, workers)

    def __call__(
        self, solve: SolveFn, points: list[tuple[OperatingConditions, dict[str, float]]]
    ) -> list[UnstableModes | None]:
        """The modes at every point, in order."""
        n = max(1, min(CHUNKS_PER_WORKER * self.workers, len(points) // MIN_POINTS_PER_CHUNK))
        if n == 1:
            return solve_chunk(SolveChunk(solve, points))
        parts = self.map_chunks(solve_chunk, [SolveChunk(solve, points[i::n]) for i in range(n)])
        out: list[UnstableModes | None] = [None] * len(points)
        for i, part in enumerate(parts):
            out[i::n] = part
        return out
