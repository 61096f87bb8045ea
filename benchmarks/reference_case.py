"""Time the seed's reference case (7 masses, single axle, N = 600, β = 1/6).

    python benchmarks/reference_case.py

Prints the median of repeated runs from scratch (bridge model built, influence
functions evaluated, loop run, responses recovered), after one warm-up run
that pays numba's (cached) compilation. The seed's own figure for its 1960
ILLIAC is minutes per case (Art. 14).
"""

from __future__ import annotations

import statistics
import time

from studytool.examples import seed_reference_run

REPEATS = 200


def main() -> None:
    seed_reference_run()  # compile or load the cached kernel
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        seed_reference_run()
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    print(f"seed reference case from scratch: median {med * 1e3:.2f} ms over {REPEATS} runs")


if __name__ == "__main__":
    main()
