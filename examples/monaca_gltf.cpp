// Converts a BVH file into a glTF 2.0 asset from C++ alone — what a game tool linking
// monaca::monaca does to get the result in the format its engine reads: read, convert (every
// stage of the paper in one call), write the .glb/.gltf (STEP keys, one per drawing; a
// camera keyed per cut) and, optionally, the schedule JSON whose SHA-256 the asset's extras
// name.
//
//   monaca_gltf IN.bvh OUT.glb|OUT.gltf [OUT.json] [koma]
#include <monaca/bvh.hpp>
#include <monaca/error.hpp>
#include <monaca/gltf.hpp>
#include <monaca/pipeline.hpp>
#include <monaca/schedule.hpp>

#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s IN.bvh OUT.glb|OUT.gltf [OUT.json] [koma]\n", argv[0]);
        return 2;
    }
    try {
        const monaca::Motion motion = monaca::read_bvh(argv[1]);
        monaca::Settings settings;
        if (argc > 4) settings.timing.koma = std::atoi(argv[4]);
        const monaca::ConversionResult result = monaca::convert(motion, settings, argv[1]);
        // The adapter: the schedule and the edited poses (one frame per drawing), nothing else.
        monaca::write_gltf(result.schedule, result.drawings, argv[2]);
        if (argc > 3) monaca::write_schedule(result.schedule, argv[3]);
        std::printf("%d drawings, %d cut(s), %d frames at %g fps -> %s (schedule %s)\n",
                    static_cast<int>(result.schedule.drawings.size()), static_cast<int>(result.schedule.cuts.size()),
                    result.schedule.num_out_frames(), result.schedule.fps_out, argv[2],
                    monaca::schedule_id(result.schedule).substr(0, 12).c_str());
        return 0;
    } catch (const monaca::Error& e) {
        std::fprintf(stderr, "monaca_gltf: %s\n", e.what());
        return 1;
    }
}
