// A signed 128-bit integer for the core's exact sums (not installed): view.cpp's half-plane
// sums are integers so that a sum is the same whatever runs it is assembled from (view.hpp:
// bit for bit across merges and searches).
//
// GCC and Clang have __int128; MSVC has none, so PortableInt128 is the same arithmetic in two
// words. It is always compiled (tests/cpp/test_int128.cpp checks it against __int128), and
// Int128 is the type the core uses: the built-in one where it exists, unless
// MONACA_PORTABLE_INT128 is defined (CMake's MONACA_SCALAR, which scripts/sanitize.sh builds,
// so CI runs every C++ test on the fallback as well).
#pragma once

#include <cmath>
#include <cstdint>

namespace monaca {
namespace detail {

/// Two's complement in two words, with the few operations the sums need. The conversion to
/// double rounds once (to nearest, ties to even), as the built-in type's does, so the scores
/// (and views) are the same on every compiler.
struct PortableInt128 {
    std::uint64_t lo = 0;
    std::int64_t hi = 0;
    PortableInt128() = default;
    PortableInt128(std::int64_t v)  // NOLINT: implicit, as an integer
        : lo(static_cast<std::uint64_t>(v)), hi(v < 0 ? -1 : 0) {}
    friend PortableInt128 operator+(PortableInt128 a, PortableInt128 b) {
        PortableInt128 r;
        r.lo = a.lo + b.lo;
        r.hi = static_cast<std::int64_t>(static_cast<std::uint64_t>(a.hi) + static_cast<std::uint64_t>(b.hi) +
                                         (r.lo < a.lo ? 1u : 0u));
        return r;
    }
    friend PortableInt128 operator-(PortableInt128 a, PortableInt128 b) {
        PortableInt128 r;
        r.lo = a.lo - b.lo;
        r.hi = static_cast<std::int64_t>(static_cast<std::uint64_t>(a.hi) - static_cast<std::uint64_t>(b.hi) -
                                         (a.lo < b.lo ? 1u : 0u));
        return r;
    }
    PortableInt128& operator+=(PortableInt128 b) { return *this = *this + b; }
    PortableInt128& operator-=(PortableInt128 b) { return *this = *this - b; }
    explicit operator double() const {
        const bool negative = hi < 0;
        std::uint64_t h = static_cast<std::uint64_t>(hi), l = lo;
        if (negative) {  // magnitude: −x = ~x + 1
            h = ~h;
            l = ~l + 1;
            if (l == 0) ++h;
        }
        double m;
        if (h == 0) {
            m = static_cast<double>(l);
        } else {
            // The top 64 bits with a sticky bit for the rest: one rounding, at bit 11 of 64.
            int shift = 64;
            while ((h >> 63) == 0) {
                h = (h << 1) | (l >> 63);
                l <<= 1;
                --shift;
            }
            m = std::ldexp(static_cast<double>(h | (l != 0 ? 1u : 0u)), shift);
        }
        return negative ? -m : m;
    }
};

#if defined(__SIZEOF_INT128__) && !defined(MONACA_PORTABLE_INT128)
__extension__ typedef __int128 Int128;
#else
using Int128 = PortableInt128;
#endif

}  // namespace detail
}  // namespace monaca
