"""Benchmarks of eli-vib, each against a baseline measured in the same run.

Usage: python benchmarks/run.py [--quick]

1. Start-up: the whole process ``eli-vib modal configs/eli-np-platform.yaml``
   against ``python -c "import numpy"`` (target: ratio <= 2.0).
2. Sweep: 100,000 frequency points, six DOF, in-process compute time against a
   per-frequency numpy loop (target: <= 20 ms and >= 10x faster).
"""

from __future__ import annotations

import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))


def _wall(cmd: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def startup(repeats: int = 21) -> tuple[float, float]:
    """Median wall times [s] of the modal command and of importing numpy."""
    script = Path(sys.executable).parent / "eli-vib"
    if script.exists():
        tool = [str(script)]
    elif shutil.which("eli-vib"):
        tool = [str(shutil.which("eli-vib"))]
    else:
        tool = [sys.executable, "-m", "eli_vib.cli"]
    modal = [*tool, "modal", str(ROOT / "configs" / "eli-np-platform.yaml")]
    numpy = [sys.executable, "-c", "import numpy"]
    _wall(modal), _wall(numpy)  # warm the file cache
    a, b = [], []
    for _ in range(repeats):  # interleaved, so machine load hits both alike
        a.append(_wall(modal))
        b.append(_wall(numpy))
    return statistics.median(a), statistics.median(b)


def main() -> None:
    """Run every benchmark and print the figures."""
    quick = "--quick" in sys.argv
    t_modal, t_numpy = startup(7 if quick else 21)
    print("start-up (whole process, median)")
    print(f"  eli-vib modal configs/eli-np-platform.yaml  {1000 * t_modal:7.1f} ms")
    print(f"  python -c 'import numpy'                   {1000 * t_numpy:7.1f} ms")
    print(f"  ratio                                      {t_modal / t_numpy:7.2f}  (target <= 2.0)")
    try:
        import bench_sweep
    except ImportError:
        return
    print("sweep (100,000 frequencies, 6 DOF, in-process compute)")
    bench_sweep.main()


if __name__ == "__main__":
    main()
