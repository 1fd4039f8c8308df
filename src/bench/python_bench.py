#!/usr/bin/env python3
"""The Python module's speed on studies: variants of the paper's case solved per second (wall time) by
equibal.solve_many on one and on two threads (medians of repetitions, the two interleaved), per second of
CPU time on one, and what making the variants (Mechanism.with_values) and a loop of equibal.solve cost.

    PYTHONPATH=build/python /usr/bin/python3 src/bench/python_bench.py [--variants 2000] [--repetitions 7]
"""
import argparse
import statistics
import time

import numpy as np

import equibal


def variants(n):
    """n variants of the paper's case: the coupler length over 0.35 ... 0.55 m, nu over 0 ... 1."""
    paper = equibal.paper()
    return [paper.with_values({"mechanism.coupler_length": float(l), "balancing.nu": float(nu)})
            for l, nu in zip(np.linspace(0.35, 0.55, n), np.tile(np.linspace(0.0, 1.0, 11), n // 11 + 1)[:n])]


def median_rate(work, n, repetitions, clock=time.perf_counter):
    """The median over `repetitions` runs of n / (the run's time on `clock`) [1/s], and every run's rate."""
    rates = []
    for _ in range(repetitions):
        start = clock()
        work()
        rates.append(n / (clock() - start))
    return statistics.median(rates), rates


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variants", type=int, default=2000)
    parser.add_argument("--repetitions", type=int, default=7)
    args = parser.parse_args()
    n, k = args.variants, args.repetitions

    make, _ = median_rate(lambda: variants(n), n, k)
    mechanisms = variants(n)
    loop, _ = median_rate(lambda: [equibal.solve(m) for m in mechanisms], n, k)
    # one and two threads interleaved, so that a change of the machine's load hits both alike
    one, two = [], []
    for _ in range(k):
        one.append(median_rate(lambda: equibal.solve_many(mechanisms, threads=1), n, 1)[0])
        two.append(median_rate(lambda: equibal.solve_many(mechanisms, threads=2), n, 1)[0])
    one_median, two_median = statistics.median(one), statistics.median(two)
    # per second of CPU time (all threads): what a core gives when other work shares the machine
    cpu, _ = median_rate(lambda: equibal.solve_many(mechanisms, threads=1), n, k, time.process_time)
    cpu_two, _ = median_rate(lambda: equibal.solve_many(mechanisms, threads=2), n, k, time.process_time)
    print(f"{n} variants of the paper's case, medians of {k} runs")
    print(f"  with_values (making the variants)  {make:9.0f} /s")
    print(f"  a loop of solve                    {loop:9.0f} /s")
    print(f"  solve_many, 1 thread               {one_median:9.0f} /s   (runs: {', '.join(f'{r:.0f}' for r in one)})")
    print(f"  solve_many, 2 threads              {two_median:9.0f} /s   (runs: {', '.join(f'{r:.0f}' for r in two)})")
    print(f"  2 threads / 1 thread               {two_median / one_median:9.2f}")
    print(f"  solve_many, 1 thread, per CPU s    {cpu:9.0f} /s")
    print(f"  solve_many, 2 threads, per CPU s   {cpu_two:9.0f} /s   (the two threads' CPU time summed)")


if __name__ == "__main__":
    main()
