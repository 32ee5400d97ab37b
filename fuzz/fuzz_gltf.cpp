// libFuzzer target for the glTF reader (issue 18's glTF input): any bytes must give a Motion
// or a monaca::Error, never a crash, a hang or an allocation the file's size does not
// justify. An accepted motion must have finite world positions, as every Motion does.
#include "monaca/error.hpp"
#include "monaca/gltf.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace monaca;
    const std::string bytes(reinterpret_cast<const char*>(data), size);
    Motion m;
    try {
        m = parse_gltf(bytes, "fuzz.glb");
    } catch (const Error&) {
        return 0;
    }
    const Positions p = world_positions(m);
    for (const Vec3& v : p.data)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) {
            std::fprintf(stderr, "fuzz_gltf: a non-finite joint position from an accepted file\n");
            std::abort();
        }
    return 0;
}
