"""solve_many equals a loop of solve, in order, and lets other Python threads run while it works."""
import threading
import time

import numpy as np

from results_view import differences, results_view


def variants(equibal, n):
    paper = equibal.paper()
    return [paper.with_values({"mechanism.coupler_length": float(l), "balancing.nu": float(nu)})
            for l, nu in zip(np.linspace(0.3, 0.6, n), np.linspace(0.0, 1.0, n))]


def test_solve_many_equals_the_loop_in_order(equibal):
    mechanisms = variants(equibal, 12)
    loop = [equibal.solve(m) for m in mechanisms]
    for threads in (1, 2, 0):
        many = equibal.solve_many(mechanisms, threads=threads)
        assert len(many) == len(loop)
        for a, b in zip(loop, many):
            assert differences(results_view(a), results_view(b)) == []
            assert a.mechanism["coupler_length_m"] == b.mechanism["coupler_length_m"] and a.nu == b.nu


def test_another_python_thread_runs_while_it_works(equibal):
    mechanisms = variants(equibal, 400)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(time.perf_counter())

    counter = threading.Thread(target=count)
    counter.start()
    time.sleep(0.05)
    try:
        start = time.perf_counter()
        solved = equibal.solve_many(mechanisms, threads=1)
        end = time.perf_counter()
    finally:
        stop.set()
        counter.join()
    assert len(solved) == 400
    # With the GIL held while it solves, the counting thread could not run in the middle of the call (it may
    # at its ends, where Python objects are made).
    quarter = (end - start) / 4
    inside = [t for t in ticks if start + quarter < t < end - quarter]
    assert end - start > 0.05, "too fast to tell"
    assert len(inside) > 1000, f"{len(inside)} ticks of the other thread in the middle half of {end - start:.3f} s"
