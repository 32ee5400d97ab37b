// glTF 2.0 output (spec §6 "Output formats"): an adapter over the neutral result, the same
// drawings, holds, edited poses, cameras and cuts the BVH writer and the Blender add-on
// consume (docs/integrators.md). Nothing is derived again: every pose is a frame of the
// conversion's `drawings` motion, every time a drawing's out_frame, every camera a cut's.
//
// What a file holds:
// - A skin over one node per joint: rest translation = the joint's OFFSET, rest rotation the
//   identity (the BVH rest pose the core uses, spec §2), inverse bind matrices from it; the
//   glTF axes are the core's (right-handed, Y up).
// - Optionally a stick-figure mesh (one octahedral bone per parent–child pair and End Site,
//   each skinned to the joint that moves it) so that any viewer shows the character.
// - One animation whose samplers are all STEP: one key per drawing at out_frame / fps_out
//   (the joints' rotations, and the translations of the translated joints), and one key per
//   cut on one camera node (translation, rotation). STEP is glTF's koma-uchi: three.js,
//   Babylon, Unity, Unreal, Godot and Blender hold each key until the next.
// - `extras.monaca` (glTF's place for application data): on the animation, per key, the
//   drawing's role (key, inbetween, obake), source frame, hold, interval and cut, and the
//   schedule's id (schedule_id: the SHA-256 of the schedule file); on the camera node, the
//   cuts with their output frame ranges and projections.
//
// And glTF input (read_gltf): a skinned animation as a Motion, so that a clip that ships as
// .glb converts like a BVH file.
#pragma once

#include "monaca/motion.hpp"
#include "monaca/schedule.hpp"

#include <string>

namespace monaca {

struct GltfOptions {
    /// GLB (one binary file), or glTF JSON with its buffer embedded as a base64 data URI
    /// (still one file, so the write stays atomic).
    bool binary = true;
    /// The stick-figure mesh skinned to the joints; off: the skeleton and camera alone.
    bool mesh = true;
    /// Metres per unit of the motion (glTF's unit is the metre): 1 keeps the motion's own
    /// numbers, as the BVH writer and Blender's BVH importer do; 0.01 turns centimetres into
    /// metres. Range (0, 1e6].
    double scale = 1.0;

    /// Throws SettingsError ("gltf.scale") outside the range.
    void validate() const;
};

/// The glTF 2.0 asset of a conversion: `schedule` and `drawings`, the motion with one frame
/// per drawing in schedule order (ConversionResult::drawings). Returns the file's bytes (GLB
/// or JSON text, as options.binary says). Throws InputError for a schedule that breaks spec
/// §6's invariants or a `drawings` motion whose frame count is not the schedule's drawing
/// count, SettingsError for bad options or a cut camera that cannot be oriented.
std::string format_gltf(const Schedule& schedule, const Motion& drawings, const GltfOptions& options = {});

/// Writes format_gltf atomically (temporary file, then rename). The container follows the
/// extension of `path`: `.glb` binary, `.gltf` JSON (any case; options.binary is ignored);
/// any other extension is a SettingsError ("path") naming both. Throws IoError on failure.
void write_gltf(const Schedule& schedule, const Motion& drawings, const std::string& path,
                const GltfOptions& options = {});

struct GltfReadOptions {
    /// The rate the animation is sampled at; 0: the file's own — extras.monaca.fps_out when
    /// a MoNACA file says it, else 1 / the shortest spacing of two keys (rounded to a whole
    /// rate when within 1 %), at most 1000. Range [0, 1000].
    double fps = 0.0;
    int skin = 0;       ///< which skin is the skeleton
    int animation = 0;  ///< which animation moves it
};

/// Reads a skinned animation (issue 18's glTF input): the skin's joints become the
/// skeleton (depth-first, parent < child, named after their nodes), the animation is
/// sampled at options.fps (LINEAR, STEP and CUBICSPLINE as glTF §3.11 defines them) from its
/// first key to its last. Rest orientations are folded into the rotations, as the core's
/// identity-rest skeleton needs (docs/integrators.md): OFFSET = the rest translation in the
/// parent's rest axes, rotation = W · L · R⁻¹ · W⁻¹ with L the animated local rotation, R the
/// rest one and W the parent's rest world orientation; non-joint ancestors of the skeleton
/// count as its rest frame. Joints with a translation curve (and the root) are translated
/// joints. Scale is not supported: a joint scaled away from 1 is an InputError, as are a
/// file without skin or animation and a sparse accessor; malformed JSON or containers are
/// ParseErrors naming `source_name`. Buffers: the GLB chunk, base64 data URIs, and (read_gltf
/// only) files beside a .gltf.
Motion parse_gltf(const std::string& bytes, const std::string& source_name = "<string>",
                  const GltfReadOptions& options = {});
/// Reads a .glb or .gltf file (see parse_gltf). Throws IoError if it cannot be opened.
Motion read_gltf(const std::string& path, const GltfReadOptions& options = {});

}  // namespace monaca
