// glTF 2.0 writer (monaca/gltf.hpp). The JSON is built with nlohmann/json, kept private to
// this file (no public header names it). Section numbers (§3.x) below are the glTF 2.0
// specification's.
#include "monaca/gltf.hpp"

#include "monaca/bvh.hpp"
#include "monaca/error.hpp"

#include <nlohmann/json.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace monaca {
namespace {

using njson = nlohmann::json;

// Component types and buffer-view targets (§5.1.3, §5.11.4).
constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kArrayBuffer = 34962;

/// The buffer and the JSON arrays that index into it (§3.6): every blob becomes one
/// bufferView and one accessor, 4-byte aligned (§3.6.2.4: an accessor's offset must be a
/// multiple of its component size, and vertex attributes of 4 bytes).
struct Builder {
    std::string bin;
    njson buffer_views = njson::array();
    njson accessors = njson::array();

    int view(const void* data, std::size_t bytes, int target) {
        while (bin.size() % 4 != 0) bin.push_back('\0');
        njson v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", bytes}};
        if (target != 0) v["target"] = target;
        bin.append(static_cast<const char*>(data), bytes);
        buffer_views.push_back(std::move(v));
        return static_cast<int>(buffer_views.size()) - 1;
    }

    int accessor(const std::vector<float>& values, const char* type, int width, int target,
                 bool bounds) {
        const int v = view(values.data(), values.size() * sizeof(float), target);
        const std::size_t count = width > 0 ? values.size() / static_cast<std::size_t>(width) : 0;
        njson a = {{"bufferView", v}, {"componentType", kFloat}, {"count", count}, {"type", type}};
        if (bounds) {  // §3.6.2.5: required on POSITION and on animation sampler inputs
            std::vector<float> lo(static_cast<std::size_t>(width), std::numeric_limits<float>::max());
            std::vector<float> hi(static_cast<std::size_t>(width), std::numeric_limits<float>::lowest());
            for (std::size_t i = 0; i < values.size(); ++i) {
                const std::size_t c = i % static_cast<std::size_t>(width);
                lo[c] = std::min(lo[c], values[i]);
                hi[c] = std::max(hi[c], values[i]);
            }
            a["min"] = lo;
            a["max"] = hi;
        }
        accessors.push_back(std::move(a));
        return static_cast<int>(accessors.size()) - 1;
    }

    int accessor_u16(const std::vector<std::uint16_t>& values, const char* type, int width, int target) {
        const int v = view(values.data(), values.size() * sizeof(std::uint16_t), target);
        accessors.push_back({{"bufferView", v},
                             {"componentType", kUnsignedShort},
                             {"count", values.size() / static_cast<std::size_t>(width)},
                             {"type", type}});
        return static_cast<int>(accessors.size()) - 1;
    }
};

/// A key time in seconds, as a float no later than `seconds`. Players hold a STEP key from
/// its time on, and Blender's importer puts a key on frame time × fps: a key rounded up past
/// its output frame would show the previous drawing on that frame, rounded down it cannot.
float key_time(double seconds) {
    float t = static_cast<float>(seconds);
    if (static_cast<double>(t) > seconds) t = std::nextafter(t, -std::numeric_limits<float>::infinity());
    return t;
}

std::vector<float> key_times(const std::vector<int>& frames, double fps, const char* what) {
    std::vector<float> out;
    out.reserve(frames.size());
    for (int f : frames) {
        const float t = key_time(f / fps);
        if (!out.empty() && !(t > out.back()))  // §3.11: inputs strictly increasing
            throw InputError(std::string("gltf: the ") + what + " at output frame " + std::to_string(f) +
                             " cannot be told apart from the one before it in single precision");
        out.push_back(t);
    }
    return out;
}

void push(std::vector<float>& v, const Vec3& p) {
    v.push_back(static_cast<float>(p.x));
    v.push_back(static_cast<float>(p.y));
    v.push_back(static_cast<float>(p.z));
}

/// glTF quaternions are (x, y, z, w) (§3.5.2), unit length; GLM's storage is too, but the
/// order is spelled out rather than relied on.
void push(std::vector<float>& v, const Quat& q) {
    const Quat n = glm::normalize(q);
    v.push_back(static_cast<float>(n.x));
    v.push_back(static_cast<float>(n.y));
    v.push_back(static_cast<float>(n.z));
    v.push_back(static_cast<float>(n.w));
}

/// The camera node's rotation: a glTF camera looks down its local −Z with +Y up (§3.10.1).
Quat camera_rotation(const Camera& c) {
    const Vec3 f = c.forward();
    const Vec3 r = glm::normalize(glm::cross(f, c.up));
    const Vec3 u = glm::cross(r, f);
    return glm::quat_cast(Mat3(r, u, -f));
}

/// The stick figure: an octahedral bone per segment in the rest pose (what the inverse bind
/// matrices undo), non-indexed triangles with flat normals, each vertex wholly on the joint
/// that moves the segment.
struct BoneMesh {
    std::vector<float> positions, normals, weights;
    std::vector<std::uint16_t> joints;

    void add_bone(const Vec3& head, const Vec3& tail, int joint) {
        const Vec3 d = tail - head;
        const double length = glm::length(d);
        const Vec3 axis = d / length;
        const Vec3 pick = std::abs(axis.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        const Vec3 u = glm::normalize(glm::cross(axis, pick));
        const Vec3 v = glm::cross(axis, u);
        const double w = 0.08 * length;  // Blender's octahedral bone proportions, a little slimmer
        const Vec3 centre = head + 0.2 * d;
        const Vec3 ring[4] = {centre + w * u, centre + w * v, centre - w * u, centre - w * v};
        for (int k = 0; k < 4; ++k) {
            triangle(head, ring[k], ring[(k + 1) % 4], centre, joint);
            triangle(tail, ring[(k + 1) % 4], ring[k], centre, joint);
        }
    }

    void triangle(Vec3 a, Vec3 b, Vec3 c, const Vec3& centre, int joint) {
        Vec3 n = glm::cross(b - a, c - a);
        if (glm::dot(n, (a + b + c) / 3.0 - centre) < 0.0) {  // counter-clockwise seen from outside (§3.7.2.1)
            std::swap(b, c);
            n = -n;
        }
        n = glm::normalize(n);
        for (const Vec3& p : {a, b, c}) {
            push(positions, p);
            push(normals, n);
            joints.insert(joints.end(), {static_cast<std::uint16_t>(joint), 0, 0, 0});
            weights.insert(weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
        }
    }

    bool empty() const { return positions.empty(); }
};

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    out.reserve((bytes.size() + 2) / 3 * 4);
    std::size_t i = 0;
    const auto byte = [&](std::size_t k) { return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[k])); };
    for (; i + 3 <= bytes.size(); i += 3) {
        const std::uint32_t n = (byte(i) << 16) | (byte(i + 1) << 8) | byte(i + 2);
        for (int s = 18; s >= 0; s -= 6) out.push_back(digits[(n >> s) & 63]);
    }
    if (i < bytes.size()) {
        const bool two = i + 1 < bytes.size();
        const std::uint32_t n = (byte(i) << 16) | (two ? byte(i + 1) << 8 : 0);
        out.push_back(digits[(n >> 18) & 63]);
        out.push_back(digits[(n >> 12) & 63]);
        out.push_back(two ? digits[(n >> 6) & 63] : '=');
        out.push_back('=');
    }
    return out;
}

void append_u32(std::string& out, std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));  // little-endian (§4.4.1)
}

/// The GLB container (§4.4): a 12-byte header, the JSON chunk padded with spaces, the BIN
/// chunk padded with zeros, each to 4 bytes.
std::string glb(std::string json, std::string bin) {
    while (json.size() % 4 != 0) json.push_back(' ');
    while (bin.size() % 4 != 0) bin.push_back('\0');
    const std::size_t total = 12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size());
    if (total > std::numeric_limits<std::uint32_t>::max())
        throw InputError("gltf: the asset is " + std::to_string(total) + " bytes, more than a GLB file can hold (4 GiB)");
    std::string out;
    out.reserve(total);
    append_u32(out, 0x46546C67);  // "glTF"
    append_u32(out, 2);
    append_u32(out, static_cast<std::uint32_t>(total));
    append_u32(out, static_cast<std::uint32_t>(json.size()));
    append_u32(out, 0x4E4F534A);  // "JSON"
    out += json;
    if (!bin.empty()) {
        append_u32(out, static_cast<std::uint32_t>(bin.size()));
        append_u32(out, 0x004E4942);  // "BIN\0"
        out += bin;
    }
    return out;
}

std::string lower_extension(const std::string& path) {
    const std::size_t slash = path.find_last_of('/');
    const std::size_t dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace

void GltfOptions::validate() const {
    if (!(scale > 0.0 && scale <= 1e6))
        throw SettingsError("gltf.scale", "value " + std::to_string(scale) + " is outside the allowed range (0, 1e6]");
}

std::string format_gltf(const Schedule& schedule, const Motion& drawings, const GltfOptions& options) {
    options.validate();
    schedule.validate();
    const int D = static_cast<int>(schedule.drawings.size());
    const int J = drawings.num_joints();
    if (drawings.num_frames() != D)
        throw InputError("gltf: the drawings motion has " + std::to_string(drawings.num_frames()) +
                         " frames but the schedule has " + std::to_string(D) + " drawings (one frame per drawing)");
    if (J < 1) throw InputError("gltf: the skeleton has no joint");
    if (options.mesh && J > 65535)  // JOINTS_0 is at most unsigned short (§3.7.3.1)
        throw InputError("gltf: " + std::to_string(J) + " joints are too many for a skinned mesh (at most 65535); "
                         "write it without the mesh");
    if (schedule.cuts.empty()) throw InputError("gltf: the schedule has no cut (a camera per cut is written)");
    for (const Cut& c : schedule.cuts) c.camera.validate();
    const Skeleton& skeleton = drawings.skeleton();
    const double s = options.scale;
    const double fps = schedule.fps_out;

    Builder b;
    njson nodes = njson::array();
    // Node 0 is the character, the parent of the root joints and the skin's skeleton root;
    // nodes 1..J are the joints in the skeleton's depth-first order.
    const int node0 = 1;
    nodes.push_back({{"name", "MoNACA"}, {"children", njson::array()}});
    std::vector<Vec3> rest_world(static_cast<std::size_t>(J));
    for (int j = 0; j < J; ++j) {
        const Joint& joint = skeleton.joint(j);
        const Vec3 offset = joint.offset * s;
        rest_world[static_cast<std::size_t>(j)] = joint.parent < 0 ? offset : rest_world[static_cast<std::size_t>(joint.parent)] + offset;
        njson n = {{"name", joint.name}};
        if (offset != Vec3(0.0)) n["translation"] = {offset.x, offset.y, offset.z};
        nodes.push_back(std::move(n));
        njson& parent = joint.parent < 0 ? nodes[0] : nodes[static_cast<std::size_t>(node0 + joint.parent)];
        if (!parent.contains("children")) parent["children"] = njson::array();
        parent["children"].push_back(node0 + j);
    }

    // The skin (§3.7.3): inverse bind matrices undo the rest pose, a pure translation here
    // because every rest rotation is the identity. MAT4 is column-major (§3.6.2.3).
    std::vector<float> ibm;
    ibm.reserve(static_cast<std::size_t>(J) * 16);
    for (int j = 0; j < J; ++j) {
        const Vec3 t = -rest_world[static_cast<std::size_t>(j)];
        const float m[16] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0,
                             static_cast<float>(t.x), static_cast<float>(t.y), static_cast<float>(t.z), 1};
        ibm.insert(ibm.end(), m, m + 16);
    }
    njson skin_joints = njson::array();
    for (int j = 0; j < J; ++j) skin_joints.push_back(node0 + j);
    njson skin = {{"name", "MoNACA_skeleton"},
                  {"inverseBindMatrices", b.accessor(ibm, "MAT4", 16, 0, false)},
                  {"skeleton", 0},
                  {"joints", skin_joints}};

    njson scene_nodes = njson::array({0});
    njson meshes = njson::array();
    njson materials = njson::array();
    if (options.mesh) {
        BoneMesh mesh;
        const double height = schedule.source.height > 0.0 ? schedule.source.height * s : 0.0;
        const double shortest = 1e-3 * height;  // a segment shorter than 0.1 % of H draws nothing
        for (int j = 0; j < J; ++j) {
            const Joint& joint = skeleton.joint(j);
            const Vec3 head = rest_world[static_cast<std::size_t>(j)];
            if (joint.parent >= 0) {
                const Vec3 from = rest_world[static_cast<std::size_t>(joint.parent)];
                if (glm::length(head - from) > shortest) mesh.add_bone(from, head, joint.parent);
            }
            if (joint.end_site && glm::length(*joint.end_site * s) > shortest)
                mesh.add_bone(head, head + *joint.end_site * s, j);
        }
        if (!mesh.empty()) {
            njson attributes = {
                {"POSITION", b.accessor(mesh.positions, "VEC3", 3, kArrayBuffer, true)},
                {"NORMAL", b.accessor(mesh.normals, "VEC3", 3, kArrayBuffer, false)},
                {"JOINTS_0", b.accessor_u16(mesh.joints, "VEC4", 4, kArrayBuffer)},
                {"WEIGHTS_0", b.accessor(mesh.weights, "VEC4", 4, kArrayBuffer, false)}};
            materials.push_back({{"name", "MoNACA_bones"},
                                 {"pbrMetallicRoughness",
                                  {{"baseColorFactor", {0.8, 0.8, 0.8, 1.0}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.7}}}});
            meshes.push_back({{"name", "MoNACA_bones"},
                              {"primitives", njson::array({{{"attributes", attributes}, {"material", 0}, {"mode", 4}}})}});
            // A skinned mesh's own node is not a joint's child (§3.7.3.1: its transform is ignored).
            nodes.push_back({{"name", "MoNACA_bones"}, {"mesh", 0}, {"skin", 0}});
            scene_nodes.push_back(static_cast<int>(nodes.size()) - 1);
        }
    }

    // The animation (§3.11): every sampler STEP, the joints keyed once per drawing.
    njson samplers = njson::array();
    njson channels = njson::array();
    const auto channel = [&](int input, int output, int node, const char* path) {
        samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "STEP"}});
        channels.push_back({{"sampler", static_cast<int>(samplers.size()) - 1}, {"target", {{"node", node}, {"path", path}}}});
    };
    std::vector<int> out_frames;
    out_frames.reserve(static_cast<std::size_t>(D));
    for (const Drawing& d : schedule.drawings) out_frames.push_back(d.out_frame);
    const int drawing_times = b.accessor(key_times(out_frames, fps, "drawing"), "SCALAR", 1, 0, true);
    const Rotations& rotations = drawings.rotations();
    for (int j = 0; j < J; ++j) {
        // A joint that never leaves its rest orientation (no rotation channels) needs no curve.
        bool moves = false;
        for (int f = 0; f < D && !moves; ++f) moves = rotations.at(f, j) != Quat(1.0, 0.0, 0.0, 0.0);
        if (!moves) continue;
        std::vector<float> values;
        values.reserve(static_cast<std::size_t>(D) * 4);
        for (int f = 0; f < D; ++f) push(values, rotations.at(f, j));
        channel(drawing_times, b.accessor(values, "VEC4", 4, 0, false), node0 + j, "rotation");
    }
    for (int j : drawings.translated_joints()) {
        std::vector<float> values;
        values.reserve(static_cast<std::size_t>(D) * 3);
        for (int f = 0; f < D; ++f) push(values, drawings.local_translation(f, j) * s);
        channel(drawing_times, b.accessor(values, "VEC3", 3, 0, false), node0 + j, "translation");
    }

    // The camera (§3.10): one node keyed once per cut, so a player looking through it cuts
    // where the schedule cuts. glTF cannot animate a projection, so the node's camera is the
    // first cut's; the core's cameras of one conversion share it (view.fov_deg,
    // view.orthographic), and the extras keep every cut's.
    const Camera& first = schedule.cuts.front().camera;
    double reach = 0.0;
    for (const Cut& c : schedule.cuts) reach = std::max(reach, glm::length(c.camera.target - c.camera.position) * s);
    const double height = std::max(schedule.source.height * s, 1e-6 * reach);
    const double znear = std::max(1e-4 * reach, 0.01 * height);
    njson camera = {{"name", "MoNACA_camera"}};
    if (first.orthographic) {
        // The core frames the shorter side (ortho_scale); glTF's xmag/ymag are half extents,
        // and the frame's aspect is the viewer's, so both get the shorter side's.
        const double mag = 0.5 * first.ortho_scale * s;
        camera["type"] = "orthographic";
        camera["orthographic"] = {{"xmag", mag}, {"ymag", mag}, {"znear", znear}, {"zfar", 4.0 * reach + 4.0 * height}};
    } else {
        // yfov is the vertical angle; with no aspectRatio the viewer's own is used, and in a
        // landscape frame the vertical side is the shorter one, which fov_deg measures.
        camera["type"] = "perspective";
        camera["perspective"] = {{"yfov", glm::radians(first.fov_deg)}, {"znear", znear}};
    }
    std::vector<int> cut_frames;
    std::vector<float> cut_translations, cut_rotations;
    njson cuts = njson::array();
    for (const Cut& c : schedule.cuts) {
        cut_frames.push_back(c.out_start);
        push(cut_translations, c.camera.position * s);
        push(cut_rotations, camera_rotation(c.camera));
        cuts.push_back({{"out_start", c.out_start},
                        {"out_end", c.out_end},
                        {"position", {c.camera.position.x * s, c.camera.position.y * s, c.camera.position.z * s}},
                        {"target", {c.camera.target.x * s, c.camera.target.y * s, c.camera.target.z * s}},
                        {"up", {c.camera.up.x, c.camera.up.y, c.camera.up.z}},
                        {"fov_deg", c.camera.fov_deg},
                        {"orthographic", c.camera.orthographic},
                        {"ortho_scale", c.camera.ortho_scale * s}});
    }
    const Vec3 p0 = first.position * s;
    const Quat q0 = glm::normalize(camera_rotation(first));
    nodes.push_back({{"name", "MoNACA_camera"},
                     {"camera", 0},
                     {"translation", {p0.x, p0.y, p0.z}},
                     {"rotation", {q0.x, q0.y, q0.z, q0.w}},
                     {"extras", {{"monaca", {{"cuts", cuts}}}}}});
    const int camera_node = static_cast<int>(nodes.size()) - 1;
    scene_nodes.push_back(camera_node);
    const int cut_times = b.accessor(key_times(cut_frames, fps, "cut"), "SCALAR", 1, 0, true);
    channel(cut_times, b.accessor(cut_translations, "VEC3", 3, 0, false), camera_node, "translation");
    channel(cut_times, b.accessor(cut_rotations, "VEC4", 4, 0, false), camera_node, "rotation");

    // The drawings, one entry per key of the joints' samplers: what a host needs to show an
    // obake as a ghost or to find a key pose, which glTF itself cannot say.
    const std::string id = schedule_id(schedule);
    njson roles = njson::array(), sources = njson::array(), holds = njson::array(), intervals = njson::array(),
          cut_of = njson::array();
    for (const Drawing& d : schedule.drawings) {
        roles.push_back(to_string(d.role));
        sources.push_back(d.source_frame);
        holds.push_back(d.hold);
        intervals.push_back(d.interval);
        cut_of.push_back(d.cut);
    }
    njson animation = {{"name", "MoNACA"},
                       {"samplers", samplers},
                       {"channels", channels},
                       {"extras",
                        {{"monaca",
                          {{"schedule_id", id},
                           {"fps_out", fps},
                           {"out_frames", schedule.num_out_frames()},
                           {"source_fps", schedule.source.fps},
                           {"drawings",
                            {{"out_frame", out_frames},
                             {"source_frame", sources},
                             {"hold", holds},
                             {"role", roles},
                             {"interval", intervals},
                             {"cut", cut_of}}}}}}}};

    njson gltf = {{"asset", {{"version", "2.0"}, {"generator", "MoNACA"}}},
                  {"scene", 0},
                  {"scenes", njson::array({{{"name", "MoNACA"}, {"nodes", scene_nodes},
                                            {"extras", {{"monaca", {{"schedule_id", id}, {"method", schedule.method}}}}}}})},
                  {"nodes", nodes},
                  {"skins", njson::array({skin})},
                  {"cameras", njson::array({camera})},
                  {"animations", njson::array({animation})}};
    if (!meshes.empty()) {
        gltf["meshes"] = meshes;
        gltf["materials"] = materials;
    }
    while (b.bin.size() % 4 != 0) b.bin.push_back('\0');
    njson buffer = {{"byteLength", b.bin.size()}};
    if (!options.binary) buffer["uri"] = "data:application/octet-stream;base64," + base64(b.bin);
    gltf["buffers"] = njson::array({buffer});
    gltf["bufferViews"] = b.buffer_views;
    gltf["accessors"] = b.accessors;
    if (!options.binary) return gltf.dump(1) + "\n";
    return glb(gltf.dump(), std::move(b.bin));
}

void write_gltf(const Schedule& schedule, const Motion& drawings, const std::string& path,
                const GltfOptions& options) {
    const std::string ext = lower_extension(path);
    if (ext != ".glb" && ext != ".gltf")
        throw SettingsError("path", path + ": a glTF file ends in .glb (binary) or .gltf (JSON)");
    GltfOptions o = options;
    o.binary = ext == ".glb";
    write_file_atomic(path, format_gltf(schedule, drawings, o));
}

}  // namespace monaca
