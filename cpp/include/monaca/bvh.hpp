// BVH reading and writing, in C++ so that game tools can use it without Python.
#pragma once

#include "monaca/motion.hpp"

#include <string>

namespace monaca {

/// How position channels combine with OFFSET. Auto picks, per file, the one that puts the
/// feet on the floor (spec issue 2): it compares the lowest foot height over the clip under
/// both readings against the character height and keeps the one closer to zero.
enum class RootConventionChoice { Auto, Replace, Add };

struct BvhReadOptions {
    RootConventionChoice convention = RootConventionChoice::Auto;
};

/// Limits that keep a hostile or corrupt file from exhausting memory (issue 10).
struct BvhLimits {
    static constexpr int max_joints = 10000;
    static constexpr long long max_frames = 50'000'000;
    static constexpr long long max_values = 2'000'000'000;  // frames × channels
    /// Frames × joints: the memory of a motion and of a conversion grows with it (rotations
    /// are kept for every joint, channels or not; convert() needs 50–70 bytes per working
    /// frame and joint), so 1e8 is about 7 GB: 7.5 hours of a 31-joint capture at 120 fps,
    /// 2.3 hours of a 100-joint one. convert() checks the same budget at its working rate.
    static constexpr long long max_frame_joints = 100'000'000;
};

/// Parses BVH text. `source_name` is used in error messages. Throws ParseError (with the
/// 1-based line) for malformed text and InputError for impossible values.
Motion parse_bvh(const std::string& text, const std::string& source_name = "<string>",
                 const BvhReadOptions& options = {});
/// Reads a BVH file. Throws IoError if it cannot be opened, ParseError if malformed.
Motion read_bvh(const std::string& path, const BvhReadOptions& options = {});

/// BVH text for the motion: the skeleton's own channel layout and rotation orders. Position
/// channels always hold the whole local translation (the Replace reading of Blender and
/// MotionBuilder), whatever convention the source was read with, so the written file plays
/// the same in any player; read_bvh's Auto choice reads it back unchanged.
std::string format_bvh(const Motion& motion);
/// Writes atomically: the text goes to a temporary file beside `path`, then is renamed
/// over it, so a failure never leaves a half-written file. Throws IoError.
void write_bvh(const Motion& motion, const std::string& path);

/// Writes `contents` to `path` atomically (temporary file + rename). Throws IoError.
void write_file_atomic(const std::string& path, const std::string& contents);

}  // namespace monaca
