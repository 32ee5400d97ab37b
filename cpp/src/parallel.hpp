// A parallel loop for the core's own use (not installed): the stages whose items are
// independent (key intervals, frames) run on a few threads, results landing in their own
// places, so that no output depends on the thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>
#include <vector>

namespace monaca {
namespace detail {

/// Calls body(0 … count − 1) on min(threads, count) threads (0 = the hardware's count), each
/// taking the next index, in the order `order` (a permutation of 0 … count − 1; empty = 0, 1,
/// …): the costliest items first, so that no thread is left with one long item at the end.
/// The errors are those of a serial run in index order: after an exception only the indices
/// below the lowest that failed still start, and that one's exception is rethrown.
template <class Body>
void parallel_for(int count, int threads, const Body& body, const std::vector<int>& order = {}) {
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    threads = std::min(threads, count);
    if (threads <= 1) {
        for (int i = 0; i < count; ++i) body(i);
        return;
    }
    std::atomic<int> next{0}, lowest_failed{count};
    std::vector<std::exception_ptr> errors(static_cast<std::size_t>(count));
    const auto work = [&] {
        for (int p; (p = next.fetch_add(1)) < count;) {
            const int i = order.empty() ? p : order[static_cast<std::size_t>(p)];
            if (i > lowest_failed.load(std::memory_order_relaxed)) continue;
            try {
                body(i);
            } catch (...) {
                errors[static_cast<std::size_t>(i)] = std::current_exception();
                for (int low = lowest_failed.load(); i < low && !lowest_failed.compare_exchange_weak(low, i);) {
                }
            }
        }
    };
    std::vector<std::thread> pool;
    pool.reserve(static_cast<std::size_t>(threads) - 1);
    for (int t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (std::thread& t : pool) t.join();
    for (const std::exception_ptr& e : errors)
        if (e) std::rethrow_exception(e);
}

/// body(first, last) over [0, count) in at most `threads` contiguous chunks of at least
/// `min_chunk` items (0 = the hardware's count), for loops whose items are cheap.
template <class Body>
void parallel_chunks(int count, int threads, int min_chunk, const Body& body) {
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const int chunks = std::max(1, std::min(threads, count / std::max(1, min_chunk)));
    parallel_for(chunks, chunks, [&](int c) {
        const long long first = static_cast<long long>(count) * c / chunks, last = static_cast<long long>(count) * (c + 1) / chunks;
        body(static_cast<int>(first), static_cast<int>(last));
    });
}

}  // namespace detail
}  // namespace monaca
