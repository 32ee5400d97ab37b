// Large fresh buffers backed by transparent huge pages where Linux offers them: a helper for
// the core's own use and the in-tree bindings', not installed (no public header includes it).
//
// Why (issue 3, the 100,000-frame benchmark): a buffer above glibc's mmap threshold (32 MB at
// most) is fresh memory on every call, and the kernel faults it in 4 KB at a time; at 100,000
// frames the positions (53 MB) and their projection (35 MB) cost more in page faults than in
// arithmetic, and a clip of 10,000 frames, whose buffers the allocator recycles, pays none,
// so the cost grew faster than the clip. Asking for huge pages before the first touch cuts
// the faults 512-fold (25 ms -> 7 ms for 53 MB measured here). numpy does the same for its
// arrays of 4 MB and more.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace monaca {
namespace detail {

/// Reserves room for `n` elements in the empty vector `v` (nothing constructed, nothing
/// touched) and, for 4 MB or more on Linux, advises the kernel to back it with huge pages.
/// Fill it with push_back / assign afterwards; a vector sized up front would touch every
/// page while zero-filling it. Advice only: without transparent huge pages nothing changes.
template <class T>
void reserve_huge(std::vector<T>& v, std::size_t n) {
    v.reserve(n);
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::size_t kHuge = std::size_t(2) << 20;  // the x86-64 / arm64 huge page
    const std::size_t bytes = n * sizeof(T);
    if (bytes < (std::size_t(4) << 20)) return;
    const auto first = reinterpret_cast<std::uintptr_t>(v.data());
    const std::uintptr_t begin = (first + kHuge - 1) & ~(kHuge - 1);
    const std::uintptr_t end = (first + bytes) & ~(kHuge - 1);
    if (end > begin) (void)madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
}

}  // namespace detail
}  // namespace monaca
