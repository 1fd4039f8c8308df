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


def test_two_calls_at_once_and_a_forked_child_equal_the_loop(equibal):
    """solve_many keeps its worker threads for the process: a second call while one runs, and a child after
    fork (which has none of the parent's threads), start threads of their own and must give the same numbers."""
    import os
    mechanisms = variants(equibal, 24)
    loop = [equibal.solve(m) for m in mechanisms]
    results = {}

    def solve_half(name, part):
        results[name] = equibal.solve_many(part, threads=2)

    threads = [threading.Thread(target=solve_half, args=(k, mechanisms[k::2])) for k in (0, 1)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for k in (0, 1):
        for a, b in zip(loop[k::2], results[k]):
            assert differences(results_view(a), results_view(b)) == []

    equibal.solve_many(mechanisms[:2], threads=2)  # the pool's threads exist before the fork
    pid = os.fork()
    if pid == 0:  # the child: exit 0 only if its solve_many on two threads equals the parent's loop
        try:
            many = equibal.solve_many(mechanisms, threads=2)
            same = all(differences(results_view(a), results_view(b)) == [] for a, b in zip(loop, many))
            os._exit(0 if same and len(many) == len(loop) else 1)
        except BaseException:
            os._exit(2)
    _, status = os.waitpid(pid, 0)
    assert os.waitstatus_to_exitcode(status) == 0
