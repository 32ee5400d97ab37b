// glTF 2.0 input (monaca/gltf.hpp): a skinned animation as a Motion. nlohmann/json stays
// private to this file, as in the writer. Section numbers (§3.x) are the glTF 2.0
// specification's.
#include "monaca/gltf.hpp"

#include "monaca/bvh.hpp"
#include "monaca/error.hpp"

#include <nlohmann/json.hpp>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace monaca {
namespace {

using njson = nlohmann::json;

struct Reader {
    std::string name;       // for messages
    std::string directory;  // of a .gltf file, for buffers beside it ("" when parsing bytes)
    njson doc;
    std::vector<std::string> buffers;

    [[noreturn]] void fail(const std::string& what) const { throw ParseError(name, 0, what); }
    [[noreturn]] void unsupported(const std::string& what) const { throw InputError(name + ": " + what); }

    const njson& item(const char* array, std::size_t i) const {
        if (!doc.contains(array) || !doc[array].is_array() || i >= doc[array].size())
            fail(std::string(array) + "[" + std::to_string(i) + "] does not exist");
        return doc[array][i];
    }

    /// An accessor as doubles, `width` per element (§3.6.2; normalized integers per §3.11).
    std::vector<double> floats(std::size_t index, int width) const {
        const njson& a = item("accessors", index);
        if (a.contains("sparse")) unsupported("accessors[" + std::to_string(index) + "] is sparse (not supported)");
        static const std::map<std::string, int> widths = {{"SCALAR", 1}, {"VEC2", 2}, {"VEC3", 3}, {"VEC4", 4}};
        const auto w = widths.find(a.value("type", ""));
        if (w == widths.end() || w->second != width)
            fail("accessors[" + std::to_string(index) + "]: expected " + std::to_string(width) + " components");
        const int type = a.value("componentType", 0);
        const bool normalized = a.value("normalized", false);
        int size = 0;
        switch (type) {
            case 5126: size = 4; break;
            case 5120: case 5121: size = 1; break;
            case 5122: case 5123: size = 2; break;
            default: fail("accessors[" + std::to_string(index) + "]: componentType " + std::to_string(type) + " is not a float");
        }
        if (type != 5126 && !normalized) fail("accessors[" + std::to_string(index) + "]: integers that are not normalized");
        const auto count = a.value("count", std::size_t{0});
        // Checked before anything is allocated: a count is only as good as the bytes behind it.
        if (!a.contains("bufferView")) {
            if (count > static_cast<std::size_t>(BvhLimits::max_frames)) fail("accessors[" + std::to_string(index) + "] is too long");
            return std::vector<double>(count * static_cast<std::size_t>(width), 0.0);  // all zeros (§3.6.2.2)
        }
        const njson& view = item("bufferViews", a["bufferView"].get<std::size_t>());
        const std::size_t b = view.value("buffer", std::size_t{0});
        if (b >= buffers.size()) fail("bufferViews[" + std::to_string(a["bufferView"].get<std::size_t>()) + "]: no buffer " + std::to_string(b));
        const std::string& buffer = buffers[b];
        const std::size_t stride = view.value("byteStride", std::size_t(size * width));
        const std::size_t start = view.value("byteOffset", std::size_t{0}) + a.value("byteOffset", std::size_t{0});
        if (count > 0 && (stride == 0 || start > buffer.size() || count > buffer.size() / stride + 1 ||
                          start + (count - 1) * stride + static_cast<std::size_t>(size * width) > buffer.size()))
            fail("accessors[" + std::to_string(index) + "] reaches past the end of its buffer");
        std::vector<double> out(count * static_cast<std::size_t>(width), 0.0);
        for (std::size_t k = 0; k < count; ++k)
            for (int c = 0; c < width; ++c) {
                const char* p = buffer.data() + start + k * stride + static_cast<std::size_t>(c * size);
                double v = 0.0;
                if (type == 5126) { float f; std::memcpy(&f, p, 4); v = f; }
                else if (type == 5120) { std::int8_t x; std::memcpy(&x, p, 1); v = std::max(x / 127.0, -1.0); }
                else if (type == 5121) { std::uint8_t x; std::memcpy(&x, p, 1); v = x / 255.0; }
                else if (type == 5122) { std::int16_t x; std::memcpy(&x, p, 2); v = std::max(x / 32767.0, -1.0); }
                else { std::uint16_t x; std::memcpy(&x, p, 2); v = x / 65535.0; }
                out[k * static_cast<std::size_t>(width) + static_cast<std::size_t>(c)] = v;
            }
        return out;
    }
};

std::uint32_t u32(const std::string& s, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(k)]);
    return v;
}

std::string unbase64(const std::string& text, const Reader& r) {
    std::string out;
    std::uint32_t acc = 0;
    int bits = 0;
    for (char ch : text) {
        int v;
        if (ch >= 'A' && ch <= 'Z') v = ch - 'A';
        else if (ch >= 'a' && ch <= 'z') v = ch - 'a' + 26;
        else if (ch >= '0' && ch <= '9') v = ch - '0' + 52;
        else if (ch == '+') v = 62;
        else if (ch == '/') v = 63;
        else if (ch == '=') break;
        else r.fail("a data URI holds a character that is not base64");
        acc = (acc << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out.push_back(static_cast<char>((acc >> bits) & 0xff));
        }
    }
    return out;
}

Vec3 vec3(const njson& node, const char* key, const Vec3& fallback) {
    if (!node.contains(key)) return fallback;
    const njson& v = node[key];
    return Vec3(v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>());
}

Quat quat(const njson& node, const char* key) {
    if (!node.contains(key)) return Quat(1.0, 0.0, 0.0, 0.0);
    const njson& v = node[key];  // x, y, z, w (§3.5.2)
    return glm::normalize(Quat(v.at(3).get<double>(), v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()));
}

/// A node's rest translation and rotation (TRS, or a matrix without scale).
void rest_of(const njson& node, Vec3& t, Quat& r, const Reader& rd, std::size_t index) {
    Vec3 s(1.0);
    if (node.contains("matrix")) {
        const njson& m = node["matrix"];  // column-major
        Mat4 M;
        for (int c = 0; c < 4; ++c)
            for (int k = 0; k < 4; ++k) M[c][k] = m.at(static_cast<std::size_t>(4 * c + k)).get<double>();
        t = Vec3(M[3]);
        Mat3 R(M);
        s = Vec3(glm::length(R[0]), glm::length(R[1]), glm::length(R[2]));
        r = glm::normalize(glm::quat_cast(R));
    } else {
        t = vec3(node, "translation", Vec3(0.0));
        r = quat(node, "rotation");
        s = vec3(node, "scale", Vec3(1.0));
    }
    if (glm::length(s - Vec3(1.0)) > 1e-3)
        rd.unsupported("nodes[" + std::to_string(index) + "] (" + node.value("name", "") + ") is scaled, which is not supported");
}

/// One animation channel, sampled (§3.11: LINEAR lerps, rotations slerp; STEP holds;
/// CUBICSPLINE is a Hermite spline over (in-tangent, value, out-tangent) triples).
struct Curve {
    std::vector<double> times, values;
    std::string interpolation;
    int width = 3;

    std::vector<double> at(double t) const {
        const std::size_t n = times.size();
        const std::size_t w = static_cast<std::size_t>(width);
        const bool cubic = interpolation == "CUBICSPLINE";
        const auto value = [&](std::size_t k) { return values.data() + (cubic ? (3 * k + 1) * w : k * w); };
        std::size_t k = static_cast<std::size_t>(std::upper_bound(times.begin(), times.end(), t) - times.begin());
        if (k == 0) return {value(0), value(0) + w};
        if (k >= n) return {value(n - 1), value(n - 1) + w};
        const std::size_t a = k - 1;
        const double dt = times[k] - times[a];
        const double u = dt > 0 ? (t - times[a]) / dt : 0.0;
        std::vector<double> out(w);
        if (interpolation == "STEP") {
            std::copy(value(a), value(a) + w, out.begin());
        } else if (cubic) {
            const double* p0 = value(a);
            const double* m0 = values.data() + (3 * a + 2) * w;  // out-tangent of a
            const double* p1 = value(k);
            const double* m1 = values.data() + (3 * k) * w;      // in-tangent of k
            const double u2 = u * u, u3 = u2 * u;
            for (std::size_t c = 0; c < w; ++c)
                out[c] = (2 * u3 - 3 * u2 + 1) * p0[c] + (u3 - 2 * u2 + u) * dt * m0[c] + (-2 * u3 + 3 * u2) * p1[c] +
                         (u3 - u2) * dt * m1[c];
        } else if (width == 4) {
            const double* p = value(a);
            const double* q = value(k);
            const Quat r = glm::slerp(Quat(p[3], p[0], p[1], p[2]), Quat(q[3], q[0], q[1], q[2]), u);
            out = {r.x, r.y, r.z, r.w};
        } else {
            for (std::size_t c = 0; c < w; ++c) out[c] = value(a)[c] * (1 - u) + value(k)[c] * u;
        }
        return out;
    }
};

Motion parse(Reader rd, const std::string& bytes, const GltfReadOptions& options) {
    require_range("gltf.fps", options.fps, 0.0, 1000.0);
    std::string json_text;
    std::string bin;
    if (bytes.size() >= 12 && bytes.compare(0, 4, "glTF") == 0) {  // §4.4
        if (u32(bytes, 4) != 2) rd.fail("a GLB container of version " + std::to_string(u32(bytes, 4)) + ", not 2");
        std::size_t at = 12;
        while (at + 8 <= bytes.size()) {
            const std::size_t length = u32(bytes, at);
            const std::uint32_t type = u32(bytes, at + 4);
            if (at + 8 + length > bytes.size()) rd.fail("a GLB chunk runs past the end of the file");
            if (type == 0x4E4F534A && json_text.empty()) json_text = bytes.substr(at + 8, length);
            else if (type == 0x004E4942 && bin.empty()) bin = bytes.substr(at + 8, length);
            at += 8 + length;
        }
        if (json_text.empty()) rd.fail("a GLB file without a JSON chunk");
    } else {
        json_text = bytes;
    }
    try {
        rd.doc = njson::parse(json_text);
    } catch (const njson::exception& e) {  // parse_error, and out_of_range for a number like 1e400
        rd.fail(std::string("not glTF JSON: ") + e.what());
    }
    if (!rd.doc.is_object() || !rd.doc.contains("asset") || rd.doc["asset"].value("version", "") != "2.0")
        rd.fail("not a glTF 2.0 asset (asset.version must be \"2.0\")");
    try {
        for (const njson& b : rd.doc.value("buffers", njson::array())) {
            if (!b.contains("uri")) {
                rd.buffers.push_back(bin);
                continue;
            }
            const std::string uri = b["uri"].get<std::string>();
            const std::size_t comma = uri.find(',');
            if (uri.rfind("data:", 0) == 0 && comma != std::string::npos) {
                rd.buffers.push_back(unbase64(uri.substr(comma + 1), rd));
            } else if (!rd.directory.empty() || uri.find(':') == std::string::npos) {
                const std::string file = rd.directory + uri;
                std::ifstream in(file, std::ios::binary);
                if (!in) throw IoError(rd.name + ": cannot open its buffer " + file);
                std::stringstream ss;
                ss << in.rdbuf();
                rd.buffers.push_back(ss.str());
            } else {
                rd.fail("buffer uri " + uri + " is neither a data URI nor a file");
            }
        }

        const njson& skin = rd.item("skins", static_cast<std::size_t>(options.skin));
        const njson& anim = rd.item("animations", static_cast<std::size_t>(options.animation));
        const std::vector<int> joint_nodes = skin.at("joints").get<std::vector<int>>();
        const std::size_t N = rd.doc.at("nodes").size();
        std::vector<int> parent_node(N, -1);
        for (std::size_t n = 0; n < N; ++n)
            for (int c : rd.doc["nodes"][n].value("children", std::vector<int>{})) {
                if (c < 0 || static_cast<std::size_t>(c) >= N) rd.fail("nodes[" + std::to_string(n) + "] has a child out of range");
                parent_node[static_cast<std::size_t>(c)] = static_cast<int>(n);
            }
        std::map<int, int> is_joint;  // node -> position in skin.joints
        for (std::size_t k = 0; k < joint_nodes.size(); ++k) is_joint[joint_nodes[k]] = static_cast<int>(k);

        // Depth-first order over the joints (parent < child), the nearest joint ancestor as
        // the parent; the rest world transform of each joint's non-joint ancestors too.
        std::vector<int> order;  // nodes
        std::map<int, int> index_of;  // node -> joint index
        std::vector<int> parents;
        std::vector<bool> visited(N, false);
        const std::function<void(int, int, int)> visit = [&](int node, int parent_joint, int depth) {
            if (visited[static_cast<std::size_t>(node)]) rd.fail("nodes[" + std::to_string(node) + "] has two parents");
            if (depth > BvhLimits::max_joints) rd.fail("the node hierarchy is deeper than " + std::to_string(BvhLimits::max_joints));
            visited[static_cast<std::size_t>(node)] = true;
            int here = parent_joint;
            if (is_joint.count(node)) {
                index_of[node] = static_cast<int>(order.size());
                order.push_back(node);
                parents.push_back(parent_joint);
                here = index_of[node];
            }
            for (int c : rd.doc["nodes"][static_cast<std::size_t>(node)].value("children", std::vector<int>{}))
                visit(c, here, depth + 1);
        };
        for (std::size_t n = 0; n < N; ++n)
            if (parent_node[n] < 0) visit(static_cast<int>(n), -1, 0);
        if (order.size() != joint_nodes.size()) rd.fail("the skin's joints are not all in the node hierarchy");

        // Rest: world rotation W and position of every node on the way down (scale-free).
        const int J = static_cast<int>(order.size());
        std::vector<Quat> rest_rot(N), world_rot(N);
        std::vector<Vec3> rest_t(N), world_pos(N);
        std::vector<bool> done(N, false);
        const std::function<void(std::size_t)> world_of = [&](std::size_t n) {
            if (done[n]) return;
            rest_of(rd.doc["nodes"][n], rest_t[n], rest_rot[n], rd, n);
            const int p = parent_node[n];
            if (p >= 0) {
                world_of(static_cast<std::size_t>(p));
                world_rot[n] = world_rot[static_cast<std::size_t>(p)] * rest_rot[n];
                world_pos[n] = world_pos[static_cast<std::size_t>(p)] + world_rot[static_cast<std::size_t>(p)] * rest_t[n];
            } else {
                world_rot[n] = rest_rot[n];
                world_pos[n] = rest_t[n];
            }
            done[n] = true;
        };
        for (int node : order) world_of(static_cast<std::size_t>(node));

        // The channels on joints.
        std::vector<Curve> rotation(static_cast<std::size_t>(J)), translation(static_cast<std::size_t>(J));
        double t0 = 1e300, t1 = -1e300, step = 1e300;
        for (const njson& ch : anim.at("channels")) {
            const int node = ch.at("target").value("node", -1);
            const std::string path = ch.at("target").value("path", "");
            if (!index_of.count(node) || (path != "rotation" && path != "translation")) continue;
            const njson& smp = anim.at("samplers").at(ch.at("sampler").get<std::size_t>());
            Curve c;
            c.width = path == "rotation" ? 4 : 3;
            c.interpolation = smp.value("interpolation", "LINEAR");
            c.times = rd.floats(smp.at("input").get<std::size_t>(), 1);
            c.values = rd.floats(smp.at("output").get<std::size_t>(), c.width);
            const std::size_t per = c.interpolation == "CUBICSPLINE" ? 3 : 1;
            if (c.times.empty() || c.values.size() != per * c.times.size() * static_cast<std::size_t>(c.width))
                rd.fail("animation sampler for node " + std::to_string(node) + " has no keys or a wrong output count");
            for (std::size_t k = 0; k < c.times.size(); ++k)
                if (!std::isfinite(c.times[k]) || (k > 0 && c.times[k] < c.times[k - 1]))
                    rd.fail("animation sampler for node " + std::to_string(node) + ": key times must be finite and increasing");
            t0 = std::min(t0, c.times.front());
            t1 = std::max(t1, c.times.back());
            for (std::size_t k = 1; k < c.times.size(); ++k)
                if (c.times[k] - c.times[k - 1] > 1e-9) step = std::min(step, c.times[k] - c.times[k - 1]);
            (path == "rotation" ? rotation : translation)[static_cast<std::size_t>(index_of[node])] = std::move(c);
        }
        if (t0 > t1) rd.unsupported("animations[" + std::to_string(options.animation) + "] moves no joint of the skin");

        double fps = options.fps;
        if (fps == 0.0 && anim.contains("extras") && anim["extras"].contains("monaca"))
            fps = anim["extras"]["monaca"].value("fps_out", 0.0);
        if (fps == 0.0) {
            fps = step < 1e300 ? 1.0 / step : 30.0;
            if (std::abs(fps - std::round(fps)) < 0.01 * fps) fps = std::round(fps);
            fps = std::min(std::max(fps, 1.0), 1000.0);
        }
        const double span = (t1 - t0) * fps;
        if (!(span < static_cast<double>(BvhLimits::max_frames)) ||
            (std::llround(span) + 1) * static_cast<long long>(order.size()) > BvhLimits::max_frame_joints)
            rd.unsupported("the animation is too long (" + std::to_string(t1 - t0) + " s at " + std::to_string(fps) +
                           " fps of " + std::to_string(order.size()) + " joints; limits: monaca/bvh.hpp)");
        const int F = static_cast<int>(std::llround(span)) + 1;

        // The rest world position of joint j's parent joint (the origin for a root).
        const auto joint_base = [&](int j) {
            const int pj = parents[static_cast<std::size_t>(j)];
            return pj >= 0 ? world_pos[static_cast<std::size_t>(order[static_cast<std::size_t>(pj)])] : Vec3(0.0);
        };
        std::vector<Joint> joints(static_cast<std::size_t>(J));
        std::vector<int> translated;
        for (int j = 0; j < J; ++j) {
            const auto n = static_cast<std::size_t>(order[static_cast<std::size_t>(j)]);
            Joint& joint = joints[static_cast<std::size_t>(j)];
            const njson& node = rd.doc["nodes"][n];
            joint.name = node.value("name", "joint_" + std::to_string(n));
            joint.parent = parents[static_cast<std::size_t>(j)];
            // OFFSET: from the parent joint's rest position, in rest world axes (identity rest).
            joint.offset = world_pos[n] - joint_base(j);
            if (joint.parent < 0 || !translation[static_cast<std::size_t>(j)].times.empty()) {
                translated.push_back(j);
                joint.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
            }
            joint.channels.insert(joint.channels.end(), {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation});
        }
        std::map<std::string, int> seen;  // node names are not unique in glTF; joint names must be
        for (Joint& joint : joints)
            if (seen[joint.name]++ > 0) joint.name += "_" + std::to_string(seen[joint.name] - 1);

        Rotations rot(F, J);
        Positions tr(F, static_cast<int>(translated.size()));
        for (int j = 0; j < J; ++j) {
            const auto n = static_cast<std::size_t>(order[static_cast<std::size_t>(j)]);
            const int p = parent_node[n];
            const Quat W = p >= 0 ? world_rot[static_cast<std::size_t>(p)] : Quat(1.0, 0.0, 0.0, 0.0);
            // The rest translation from the parent joint to this node's parent: non-joint
            // nodes between them (or above the root) are a fixed part of the rest frame.
            const Vec3 above = (p >= 0 ? world_pos[static_cast<std::size_t>(p)] : Vec3(0.0)) - joint_base(j);
            const Quat R_inv = glm::inverse(rest_rot[n]);
            const Quat W_inv = glm::inverse(W);
            const Curve& rc = rotation[static_cast<std::size_t>(j)];
            const Curve& tc = translation[static_cast<std::size_t>(j)];
            const auto slot = std::find(translated.begin(), translated.end(), j);
            for (int f = 0; f < F; ++f) {
                const double t = t0 + f / fps;
                Quat L = rest_rot[n];
                if (!rc.times.empty()) {
                    const std::vector<double> q = rc.at(t);
                    L = glm::normalize(Quat(q[3], q[0], q[1], q[2]));
                }
                rot.at(f, j) = glm::normalize(W * L * R_inv * W_inv);
                if (slot != translated.end()) {
                    Vec3 local = rest_t[n];
                    if (!tc.times.empty()) {
                        const std::vector<double> v = tc.at(t);
                        local = Vec3(v[0], v[1], v[2]);
                    }
                    tr.at(f, static_cast<int>(slot - translated.begin())) = above + W * local;
                }
            }
        }
        return Motion(Skeleton(std::move(joints)), fps, std::move(rot), std::move(translated), std::move(tr));
    } catch (const njson::exception& e) {
        rd.fail(std::string("unexpected glTF content: ") + e.what());
    }
}

}  // namespace

Motion parse_gltf(const std::string& bytes, const std::string& source_name, const GltfReadOptions& options) {
    Reader rd;
    rd.name = source_name;
    return parse(std::move(rd), bytes, options);
}

Motion read_gltf(const std::string& path, const GltfReadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path + ": cannot open the file (" + std::strerror(errno) + ")");
    std::stringstream ss;
    ss << in.rdbuf();
    Reader rd;
    rd.name = path;
    const std::size_t slash = path.find_last_of('/');
    rd.directory = slash == std::string::npos ? "./" : path.substr(0, slash + 1);
    return parse(std::move(rd), ss.str(), options);
}

}  // namespace monaca
