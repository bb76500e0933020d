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

SCHEMES = ("tcp", "tls")
"""Protocols of a scheduler address (``tcp://HOST:PORT``, ``tls://HOST:PORT``)."""


def scheduler_address(text: str) -> str:
    """A scheduler address checked before any connection is tried.

    ``tcp://HOST:PORT`` (or ``tls://``; ``HOST:PORT`` means tcp), the port
    1 to 65535. A bad address is refused at once instead of after the
    connection's time-out.

    Raises
    ------
    ValueError
        Not such an address (the message says what is wrong).
    """
    scheme, sep, rest = text.strip().partition("://")
    if not sep:
        scheme, rest = "tcp", text.strip()
    if scheme.lower() not in SCHEMES:
        raise ValueError(f"unknown protocol {scheme!r}: give tcp://HOST:PORT")
    host, colon, port = rest.rpartition(":")
    if not colon or not host.strip("[]") or not port.isdigit():
        raise ValueError("not an address: give tcp://HOST:PORT")
    if not 1 <= int(port) <= 65535:
        raise ValueError(f"port {port} out of range (1 to 65535)")
    return f"{scheme.lower()}://{host}:{int(port)}"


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
        with Client(scheduler_address(scheduler), timeout="10s") as c:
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
    track: Any = None,
) -> StudyResult:
    """:func:`eli_vib.analysis.study.evaluate` with the chunks on a cluster.

    ``track`` (an :class:`eli_vib.analysis.tracking.Tracker`) tracks each
    chunk's modes against the base design's, as in process: the same chunks
    and merge, so the result equals the in-process one.
    """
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
            track=track,
            pure=False,
        )
        for s in starts
    ]
    results = (f.result() for f in futures)
    result = merge(
        params,
        v,
        starts,
        results,
        keep=keep,
        progress=progress,
        checked=verdicts is not None,
    )
    if track is not None:
        result.mode_labels = track.labels
    return result
