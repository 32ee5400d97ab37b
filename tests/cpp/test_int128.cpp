// The portable 128-bit integer of view.cpp's exact sums (cpp/src/int128.hpp, a private
// header: MSVC has no __int128, so its builds take PortableInt128). Checked against the
// compiler's __int128 on edge and random values: the same two's complement bits after every
// operation and the same double after the conversion, which is all the views read, so the
// views are the same on every compiler. ("Eq. (1): the views are the same with either
// 128-bit integer" in test_view.cpp checks the views themselves in both builds.)
#include "int128.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

using monaca::detail::PortableInt128;

namespace {

constexpr std::int64_t kMin64 = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kMax64 = std::numeric_limits<std::int64_t>::max();

// hi · 2^64 + lo, built with the operations the core uses alone (construction from int64,
// + and −), so that it means the same for either type.
template <class I>
I from_words(std::int64_t hi, std::uint64_t lo) {
    I v = hi;
    for (int i = 0; i < 64; ++i) v = v + v;
    const I half = static_cast<std::int64_t>(lo >> 1);
    v += half;
    v += half;
    if ((lo & 1u) != 0) v += 1;
    return v;
}

std::uint64_t bits(double x) {
    std::uint64_t b;
    std::memcpy(&b, &x, sizeof b);
    return b;
}

TEST_CASE("int128: the portable conversion rounds once, to nearest, ties to even") {
    // These hold on any compiler: the values are exact powers of two and their ties.
    CHECK(static_cast<double>(from_words<PortableInt128>(0, 0)) == 0.0);
    CHECK(static_cast<double>(PortableInt128(-1)) == -1.0);
    CHECK(static_cast<double>(PortableInt128(kMin64)) == -std::ldexp(1.0, 63));
    CHECK(static_cast<double>(from_words<PortableInt128>(1, 0)) == std::ldexp(1.0, 64));
    CHECK(static_cast<double>(from_words<PortableInt128>(kMin64, 0)) == -std::ldexp(1.0, 127));
    // 2^64 + 2^11 lies halfway between two doubles: to the even one, 2^64; one more rounds up.
    CHECK(static_cast<double>(from_words<PortableInt128>(1, std::uint64_t(1) << 11)) == std::ldexp(1.0, 64));
    CHECK(static_cast<double>(from_words<PortableInt128>(1, (std::uint64_t(1) << 11) + 1)) ==
          std::ldexp(1.0, 64) + std::ldexp(1.0, 12));
    // 2^100 + 2^47 + 1: the 1 lies below the top 64 bits and only the sticky bit keeps it
    // from being read as a tie (which would round down to 2^100).
    CHECK(static_cast<double>(from_words<PortableInt128>(std::int64_t(1) << 36, (std::uint64_t(1) << 47) + 1)) ==
          std::ldexp(1.0, 100) + std::ldexp(1.0, 48));
    CHECK(static_cast<double>(from_words<PortableInt128>(-(std::int64_t(1) << 36), (std::uint64_t(1) << 47) + 1)) ==
          -std::ldexp(1.0, 100) + std::ldexp(1.0, 47));
    // The largest value rounds up to 2^127.
    CHECK(static_cast<double>(from_words<PortableInt128>(kMax64, ~std::uint64_t(0))) == std::ldexp(1.0, 127));
}

#if defined(__SIZEOF_INT128__)
__extension__ typedef __int128 Builtin;
__extension__ typedef unsigned __int128 BuiltinUnsigned;

// The portable value and the built-in one side by side.
struct Pair {
    PortableInt128 p;
    Builtin b;
};

Pair pair(std::int64_t hi, std::uint64_t lo) { return {from_words<PortableInt128>(hi, lo), from_words<Builtin>(hi, lo)}; }

bool same(const Pair& v) {
    const auto u = static_cast<BuiltinUnsigned>(v.b);
    const bool words = v.p.lo == static_cast<std::uint64_t>(u) &&
                       static_cast<std::uint64_t>(v.p.hi) == static_cast<std::uint64_t>(u >> 64);
    // Bit for bit: the views compare scores exactly.
    return words && bits(static_cast<double>(v.p)) == bits(static_cast<double>(v.b));
}

TEST_CASE("int128: edge values have the bits and the double of __int128") {
    const std::vector<std::uint64_t> low = {0,
                                            1,
                                            2,
                                            (std::uint64_t(1) << 11) - 1,
                                            std::uint64_t(1) << 11,
                                            (std::uint64_t(1) << 11) + 1,
                                            (std::uint64_t(1) << 53) - 1,
                                            (std::uint64_t(1) << 53) + 1,
                                            std::uint64_t(1) << 63,
                                            (std::uint64_t(1) << 63) + 1,
                                            ~std::uint64_t(0) - 1,
                                            ~std::uint64_t(0)};
    const std::vector<std::int64_t> high = {0,  1,  -1,      2,      -2,     std::int64_t(1) << 28,
                                            -(std::int64_t(1) << 28), kMax64, kMin64, kMax64 - 1, kMin64 + 1};
    for (std::int64_t hi : high)
        for (std::uint64_t lo : low) {
            const Pair v = pair(hi, lo);
            CAPTURE(hi);
            CAPTURE(lo);
            CHECK(same(v));
        }
    // Carries and borrows across the words.
    for (std::int64_t hi : {std::int64_t(0), std::int64_t(-1), std::int64_t(5), std::int64_t(-6)}) {
        const Pair a = pair(hi, ~std::uint64_t(0));
        const Pair one{PortableInt128(1), Builtin(1)};
        CHECK(same({a.p + one.p, a.b + one.b}));
        const Pair z = pair(hi, 0);
        CHECK(same({z.p - one.p, z.b - one.b}));
    }
    for (std::int64_t x : {std::int64_t(0), std::int64_t(1), std::int64_t(-1), kMin64, kMax64})
        CHECK(same({PortableInt128(x), Builtin(x)}));
}

TEST_CASE("int128: random sums and differences have the bits and the double of __int128") {
    std::mt19937_64 rng(20261220);
    // Values of every magnitude up to 2^125 (hi below 2^61), so that a sum or difference of
    // two never leaves the signed range, where __int128 itself would be undefined.
    const auto draw = [&]() {
        const int top = static_cast<int>(rng() % 126);  // the magnitude's bit length
        std::uint64_t lo = rng(), hi = rng();
        if (top <= 64) {
            lo = top == 0 ? 0 : lo >> (64 - top);
            hi = 0;
        } else {
            hi >>= (128 - top);
        }
        Pair v = pair(static_cast<std::int64_t>(hi), lo);
        if ((rng() & 1u) != 0) v = {PortableInt128(0) - v.p, Builtin(0) - v.b};
        return v;
    };
    for (int i = 0; i < 20000; ++i) {
        const Pair a = draw(), b = draw();
        REQUIRE(same(a));
        REQUIRE(same(b));
        REQUIRE(same({a.p + b.p, a.b + b.b}));
        REQUIRE(same({a.p - b.p, a.b - b.b}));
        Pair c = a;
        c.p += b.p;
        c.b += b.b;
        c.p -= a.p;
        c.b -= a.b;
        REQUIRE(same(c));
        REQUIRE(same({c.p - b.p, c.b - b.b}));  // back to zero
    }
    // Long running sums of quantized terms (|term| < 2^60, as view.cpp's), the way the
    // prefix sums are built.
    Pair sum{PortableInt128(0), Builtin(0)};
    for (int i = 0; i < 200000; ++i) {
        const auto term = static_cast<std::int64_t>(rng() >> 4) - (std::int64_t(1) << 59);
        sum = {sum.p + PortableInt128(term), sum.b + Builtin(term)};
        if (i % 1000 == 0) REQUIRE(same(sum));
    }
    CHECK(same(sum));
}
#endif

}  // namespace
