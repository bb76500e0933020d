"""Studies past one machine: the same chunks on a Dask cluster (``eli-vib[dask]``).

Each chunk is :func:`eli_vib.analysis.study.evaluate_chunk`, a pure
function of its values, so a cluster gives the same numbers as the
in-process run for the same seed, whatever the number of workers. Dask is
imported only here, only when asked for.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

from eli_vib.analysis.study import (
    CHUNK,
    Screen,
    StudyResult,
    Verdicts,
    evaluate_chunk,
    merge,
)
from eli_vib.design import StudyBase, StudyParameter

MISSING_DASK = (
    "running on a Dask cluster needs dask.distributed: pip install "
    "'dask[distributed]' (or, from the eli-vib source folder, pip install '.[dask]')"
)


@contextmanager
def client(scheduler: str | None = None, workers: int | None = None) -> Iterator[Any]:
    """A ``dask.distributed.Client``: of ``scheduler``, or of a LocalCluster.

    Raises
    ------
    ImportError
        With :data:`MISSING_DASK` when the extra is not installed.
    """
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as exc:
        raise ImportError(MISSING_DASK) from exc
    if scheduler is not None:
        with Client(scheduler, timeout="10s") as c:
            yield c
        return
    with (
        LocalCluster(
            n_workers=workers or 1,
            threads_per_worker=1,
            processes=True,
            host="127.0.0.1",
            dashboard_address=":0",  # any free port: never clashes with another cluster
        ) as cluster,
        Client(cluster) as c,
    ):
        yield c


def evaluate_on(
    dask_client: Any,
    base: StudyBase,
    params: Sequence[StudyParameter],
    values: np.ndarray,
    *,
    verdicts: Verdicts | None = None,
    needs_shapes: bool = False,
    screen: Screen | None = None,
    keep: bool = True,
    progress: Callable[[int, int], None] | None = None,
    chunk: int = CHUNK,
) -> StudyResult:
    """:func:`eli_vib.analysis.study.evaluate` with the chunks on a cluster."""
    v = np.asarray(values, dtype=float)
    starts = list(range(0, v.shape[0], chunk))
    shared = dask_client.scatter(base, broadcast=True)
    futures = [
        dask_client.submit(
            evaluate_chunk,
            shared,
            list(params),
            v[s : s + chunk],
            verdicts,
            needs_shapes,
            screen,
            pure=False,
        )
        for s in starts
    ]
    results = (f.result() for f in futures)
    return merge(
        params,
        v,
        starts,
        results,
        keep=keep,
        progress=progress,
        checked=verdicts is not None,
    )
