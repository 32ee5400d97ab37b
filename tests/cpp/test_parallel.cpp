// The core's parallel loop (cpp/src/parallel.hpp, a private header): every index runs once
// whatever the order and thread count, and an exception is the one a serial run in index
// order would throw, also when the items are taken costliest first.
#include "parallel.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <atomic>
#include <numeric>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

using monaca::detail::parallel_for;

TEST_CASE("parallel_for runs every index once in any order and thread count") {
    for (int threads : {1, 2, 3, 8})
        for (bool reversed : {false, true}) {
            const int count = 97;
            std::vector<int> order(count);
            std::iota(order.begin(), order.end(), 0);
            if (reversed) std::reverse(order.begin(), order.end());
            std::vector<std::atomic<int>> runs(count);
            parallel_for(count, threads, [&](int i) { ++runs[static_cast<std::size_t>(i)]; }, order);
            for (const std::atomic<int>& r : runs) CHECK(r.load() == 1);
        }
}

TEST_CASE("parallel_for rethrows the exception of the lowest failing index, as a serial run") {
    std::mt19937 rng(7);
    for (int trial = 0; trial < 50; ++trial) {
        const int count = 40;
        std::vector<int> order(count);
        std::iota(order.begin(), order.end(), 0);
        std::shuffle(order.begin(), order.end(), rng);
        // Three failing indices; the lowest of them is what a serial run throws first.
        std::vector<int> failing{static_cast<int>(rng() % count), static_cast<int>(rng() % count),
                                 static_cast<int>(rng() % count)};
        const int lowest = *std::min_element(failing.begin(), failing.end());
        for (int threads : {1, 2, 4}) {
            std::string what;
            try {
                parallel_for(count, threads, [&](int i) {
                    if (std::find(failing.begin(), failing.end(), i) != failing.end())
                        throw std::runtime_error(std::to_string(i));
                }, order);
            } catch (const std::runtime_error& e) {
                what = e.what();
            }
            CHECK(what == std::to_string(lowest));
        }
    }
}
