#include "worker_pool.hpp"

#include <algorithm>
#include <condition_variable>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include <unistd.h>

namespace equibal::python {

namespace {

struct Pool {
    std::mutex busy;  // held for a whole run: one run at a time uses the pool
    std::mutex state;
    std::condition_variable wake, finished;
    std::size_t workers = 0;                  // threads started (detached, waiting on `wake`)
    const std::function<void()>* job = nullptr;
    std::size_t unclaimed = 0;                // workers still to start the job
    std::size_t running = 0;                  // workers inside the job
    const pid_t owner = ::getpid();           // a forked child has none of the workers
};

// Never destroyed: the workers wait on its condition variable until the process ends.
Pool& pool() {
    static Pool* const instance = new Pool;
    return *instance;
}

void serve(Pool& p) {
    std::unique_lock<std::mutex> lock(p.state);
    for (;;) {
        p.wake.wait(lock, [&] { return p.unclaimed > 0; });
        --p.unclaimed;
        ++p.running;
        const std::function<void()>& job = *p.job;
        lock.unlock();
        job();
        lock.lock();
        if (--p.running == 0 && p.unclaimed == 0) p.finished.notify_all();
    }
}

void run_on_fresh_threads(std::size_t count, const std::function<void()>& work) {
    std::vector<std::thread> threads;
    for (std::size_t t = 1; t < count; ++t) threads.emplace_back(work);
    work();
    for (std::thread& t : threads) t.join();
}

}  // namespace

void run_on_threads(std::size_t count, const std::function<void()>& work) {
    if (count <= 1) return work();
    Pool& p = pool();
    if (::getpid() != p.owner) return run_on_fresh_threads(count, work);
    std::unique_lock<std::mutex> busy(p.busy, std::try_to_lock);
    if (!busy.owns_lock()) return run_on_fresh_threads(count, work);

    std::unique_lock<std::mutex> lock(p.state);
    while (p.workers < count) {
        try {
            std::thread(serve, std::ref(p)).detach();
        } catch (const std::system_error&) {
            break;  // no more threads to be had: run on those there are
        }
        ++p.workers;
    }
    // The caller works too only if the pool is short of threads (its arena, Python's, then keeps pulling
    // fresh pages into the workers' arenas: see the header).
    const bool caller_works = p.workers < count;
    p.job = &work;
    p.unclaimed = caller_works ? p.workers : count;
    lock.unlock();
    p.wake.notify_all();
    if (caller_works) work();
    lock.lock();
    p.finished.wait(lock, [&] { return p.unclaimed == 0 && p.running == 0; });
    p.job = nullptr;
}

}  // namespace equibal::python
