#pragma once
// The threads that solve_many works on, kept for the life of the process.
//
// Why: 335 kB of results per solution of the paper's case are written into the malloc arena of the thread
// that solves it. Measured on an idle machine (2026-12-21, 2000 variants of the paper's case, the page faults
// counted with getrusage): with fresh threads per call, or with Python's own thread solving beside one kept
// worker, the worker's arena took fresh pages in every call (8,000-20,000 page faults a call, in the worker
// alone) and two threads solved 1.36-1.66 times as many variants a second as one. With the work only on
// threads kept for the process, which reuse their arenas, the faults stop after the first call and two threads
// solve 1.7-1.9 times as many. (The cause inside glibc's arenas was not pinned down; glibc's trim and mmap
// thresholds did not change it.) README, "Python", gives the benchmark.
#include <cstddef>
#include <functional>

namespace equibal::python {

// Runs `work` on `count` kept threads at once (the calling thread only waits; with count <= 1 it runs `work`
// itself) and returns when every one has returned. `work` must not throw. When another call is running (solve_many from two Python threads at
// once), or in a child process after fork, this call starts threads of its own instead.
void run_on_threads(std::size_t count, const std::function<void()>& work);

}  // namespace equibal::python
