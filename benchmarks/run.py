"""Benchmarks of eli-vib, each against a baseline measured in the same run.

Usage: python benchmarks/run.py [--quick]

1. Start-up: the whole process ``eli-vib modal configs/eli-np-platform.yaml``
   against ``python -c "import numpy"`` (target: ratio <= 2.0).
2. Sweep: 100,000 frequency points, six DOF, in-process compute time against a
   per-frequency numpy loop (target: <= 20 ms and >= 10x faster).
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))


def _wall(cmd: list[str], env: dict[str, str] | None = None) -> float:
    t0 = time.perf_counter()
    subprocess.run(
        cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env
    )
    return time.perf_counter() - t0


def startup(repeats: int = 21) -> tuple[float, float, float]:
    """Median wall times [s]: modal (cache warm), modal (no cache), numpy import."""
    script = Path(sys.executable).parent / "eli-vib"
    if script.exists():
        tool = [str(script)]
    elif shutil.which("eli-vib"):
        tool = [str(shutil.which("eli-vib"))]
    else:
        tool = [sys.executable, "-m", "eli_vib.cli"]
    modal = [*tool, "modal", str(ROOT / "configs" / "eli-np-platform.yaml")]
    numpy = [sys.executable, "-c", "import numpy"]
    cold_env = {**os.environ, "ELI_VIB_NO_CACHE": "1"}
    _wall(modal), _wall(numpy)  # warm the OS file cache and eli-vib's cache
    a, b, c = [], [], []
    for _ in range(repeats):  # interleaved, so machine load hits all alike
        a.append(_wall(modal))
        b.append(_wall(modal, cold_env))
        c.append(_wall(numpy))
    return statistics.median(a), statistics.median(b), statistics.median(c)


def main() -> None:
    """Run every benchmark and print the figures."""
    quick = "--quick" in sys.argv
    t_warm, t_cold, t_numpy = startup(7 if quick else 21)
    print("start-up (whole process, median of interleaved runs)")
    print(f"  python -c 'import numpy'                       {1000 * t_numpy:7.1f} ms")
    print(
        f"  eli-vib modal configs/eli-np-platform.yaml     {1000 * t_warm:7.1f} ms"
        f"   ratio {t_warm / t_numpy:5.2f}  (validated-file cache hit; target <= 2.0)"
    )
    print(
        f"  ... with ELI_VIB_NO_CACHE=1 (validates)        {1000 * t_cold:7.1f} ms"
        f"   ratio {t_cold / t_numpy:5.2f}  (first run on a file: pydantic import)"
    )
    try:
        import bench_sweep
    except ImportError:
        return
    print("sweep (100,000 frequencies, 6 DOF, in-process compute)")
    bench_sweep.main()


if __name__ == "__main__":
    main()
