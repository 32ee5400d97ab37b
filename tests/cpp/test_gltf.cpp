// The glTF writer (monaca/gltf.hpp). The asset's JSON is read back here with nlohmann/json,
// the library the writer builds it with, and the binary chunk is decoded by hand from the
// GLB layout of glTF 2.0 §4.4; the independent readers (pygltflib, Blender's importer) are
// in tests/python/test_gltf.py and tests/blender.
#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
#include "monaca/gltf.hpp"
#include "monaca/schedule.hpp"
#include "monaca/timing.hpp"
#include "test_helpers.hpp"

#include "../../cpp/src/sha256.hpp"  // the private digest, checked against FIPS 180-4's examples

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

using namespace monaca;
namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

/// Two key intervals (koma 3 and 2), an obake in the second, two cuts; and the drawings'
/// poses taken from a small BVH clip.
struct Fixture {
    Schedule schedule;
    Motion drawings;

    Fixture() {
        IntervalTiming a{0, 60, 3, HoldPlacement::Start, {20, 40}, {}, 0};
        IntervalTiming b{60, 100, 2, HoldPlacement::Start, {70, 90}, {80}, 1};
        std::vector<Drawing> d = lay_out({a, b}, 120, 24);
        schedule.source.num_frames = 101;
        schedule.source.height = 40.0;
        schedule.keyposes = {0, 60, 100};
        for (const IntervalTiming& iv : {a, b}) {
            IntervalSchedule is;
            is.start = iv.start;
            is.end = iv.end;
            is.koma = iv.koma;
            is.inbetweens = iv.inbetweens;
            is.obake = iv.obake;
            if (!iv.obake.empty()) is.omitted = FrameRange{iv.obake.front(), iv.obake.back()};
            schedule.intervals.push_back(is);
        }
        const int split = d[3].out_frame;  // the second cut starts on the fourth drawing
        for (Drawing& x : d) x.cut = x.out_frame >= split ? 1 : 0;
        schedule.drawings = d;
        Camera c0, c1;
        c0.position = Vec3(0, 10, 60);
        c0.target = Vec3(0, 10, 0);
        c1.position = Vec3(50, 12, 20);
        c1.target = Vec3(2, 10, 0);
        schedule.cuts = {{0, split, c0}, {split, schedule.num_out_frames(), c1}};
        schedule.validate();
        const Motion clip = parse_bvh(monaca_test::small_bvh(101), "small.bvh");
        std::vector<int> frames;
        for (const Drawing& x : d) frames.push_back(x.source_frame);
        drawings = clip.select_frames(frames, 24.0);
    }
};

std::uint32_t u32(const std::string& s, std::size_t at) {
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(s[at + static_cast<std::size_t>(k)]);
    return v;
}

/// A GLB file split into its JSON and BIN chunks, with the container checks of §4.4.
struct Glb {
    Json json;
    std::string bin;

    explicit Glb(const std::string& bytes) {
        REQUIRE(bytes.size() >= 20);
        CHECK(u32(bytes, 0) == 0x46546C67u);  // "glTF"
        CHECK(u32(bytes, 4) == 2u);
        CHECK(u32(bytes, 8) == bytes.size());
        const std::uint32_t json_length = u32(bytes, 12);
        CHECK(u32(bytes, 16) == 0x4E4F534Au);  // "JSON"
        CHECK(json_length % 4 == 0);
        json = Json::parse(bytes.substr(20, json_length));
        const std::size_t at = 20 + json_length;
        REQUIRE(bytes.size() >= at + 8);
        const std::uint32_t bin_length = u32(bytes, at);
        CHECK(u32(bytes, at + 4) == 0x004E4942u);  // "BIN\0"
        CHECK(bin_length % 4 == 0);
        CHECK(at + 8 + bin_length == bytes.size());
        bin = bytes.substr(at + 8, bin_length);
    }

    const Json& at(const char* key, std::size_t i) const { return json.at(key)[i]; }

    /// The floats of accessor `a` (componentType FLOAT, tightly packed).
    std::vector<float> floats(int a) const {
        const Json& acc = at("accessors", static_cast<std::size_t>(a));
        CHECK(acc.at("componentType").get<double>() == 5126);
        const Json& view = at("bufferViews", static_cast<std::size_t>(acc.at("bufferView").get<double>()));
        const auto offset = static_cast<std::size_t>(view.at("byteOffset").get<double>());
        const auto length = static_cast<std::size_t>(view.at("byteLength").get<double>());
        CHECK(offset % 4 == 0);
        REQUIRE(offset + length <= bin.size());
        std::vector<float> out(length / 4);
        std::memcpy(out.data(), bin.data() + offset, length);
        return out;
    }
};

int number(const Json& j, const char* key) { return static_cast<int>(j.at(key).get<double>()); }

}  // namespace

TEST_CASE("glTF: one STEP animation, a key per drawing at out_frame / fps_out, the poses of the drawings") {
    const Fixture fx;
    const Glb g(format_gltf(fx.schedule, fx.drawings));
    CHECK(g.json.at("asset").at("version").get<std::string>() == "2.0");
    const int J = fx.drawings.num_joints();
    const auto D = fx.schedule.drawings.size();
    REQUIRE(g.json.at("animations").size() == 1);
    const Json& anim = g.at("animations", 0);
    const auto& samplers = anim.at("samplers");
    const auto& channels = anim.at("channels");
    REQUIRE(samplers.size() == channels.size());
    int rotations = 0, translations = 0;
    const int camera_node = static_cast<int>(g.json.at("nodes").size()) - 1;
    for (std::size_t c = 0; c < channels.size(); ++c) {
        const Json& s = samplers[static_cast<std::size_t>(number(channels[c], "sampler"))];
        CHECK(s.at("interpolation").get<std::string>() == "STEP");
        const int node = number(channels[c].at("target"), "node");
        const std::string path = channels[c].at("target").at("path").get<std::string>();
        const std::vector<float> times = g.floats(number(s, "input"));
        const std::vector<float> values = g.floats(number(s, "output"));
        if (node == camera_node) {
            REQUIRE(times.size() == fx.schedule.cuts.size());
            for (std::size_t k = 0; k < times.size(); ++k)
                CHECK(times[k] == doctest::Approx(fx.schedule.cuts[k].out_start / 24.0).epsilon(1e-6));
            continue;
        }
        REQUIRE(times.size() == D);
        for (std::size_t k = 0; k < D; ++k) {
            const double exact = fx.schedule.drawings[k].out_frame / 24.0;
            // No later than the drawing's time, and the nearest float below it (§ key_time).
            CHECK(static_cast<double>(times[k]) <= exact);
            CHECK(static_cast<double>(std::nextafter(times[k], 1e9f)) > exact);
        }
        const int j = node - 1;  // node 0 is the character, joints follow in skeleton order
        REQUIRE(j >= 0);
        REQUIRE(j < J);
        if (path == "rotation") {
            ++rotations;
            REQUIRE(values.size() == 4 * D);
            for (std::size_t k = 0; k < D; ++k) {
                const Quat& q = fx.drawings.rotations().at(static_cast<int>(k), j);
                const Quat got(values[4 * k + 3], values[4 * k], values[4 * k + 1], values[4 * k + 2]);  // x, y, z, w
                CHECK_QUAT_EQ(got, q, 1e-6);
            }
        } else {
            CHECK(path == "translation");
            ++translations;
            REQUIRE(values.size() == 3 * D);
            for (std::size_t k = 0; k < D; ++k)
                CHECK_VEC3_NEAR(Vec3(values[3 * k], values[3 * k + 1], values[3 * k + 2]),
                                fx.drawings.local_translation(static_cast<int>(k), j), 1e-5);
        }
    }
    CHECK(rotations == J);  // every joint of the small clip rotates
    CHECK(translations == 1);

    // The roles and the schedule's id in the extras, one entry per key.
    const Json& extras = anim.at("extras").at("monaca");
    CHECK(extras.at("schedule_id").get<std::string>() == schedule_id(fx.schedule));
    const auto& roles = extras.at("drawings").at("role");
    REQUIRE(roles.size() == D);
    for (std::size_t k = 0; k < D; ++k) CHECK(roles[k].get<std::string>() == to_string(fx.schedule.drawings[k].role));
    CHECK(std::count_if(roles.begin(), roles.end(), [](const Json& r) { return r.get<std::string>() == "obake"; }) == 1);
}

TEST_CASE("glTF: a skin whose inverse bind matrices undo the rest pose, a skinned mesh, the cut camera") {
    const Fixture fx;
    const Glb g(format_gltf(fx.schedule, fx.drawings));
    const Json& skin = g.at("skins", 0);
    const auto& joints = skin.at("joints");
    const int J = fx.drawings.num_joints();
    REQUIRE(static_cast<int>(joints.size()) == J);
    const std::vector<float> ibm = g.floats(number(skin, "inverseBindMatrices"));
    REQUIRE(ibm.size() == 16u * static_cast<std::size_t>(J));
    // The rest world position of each joint, from the node hierarchy as written.
    std::vector<Vec3> rest(static_cast<std::size_t>(J), Vec3(0.0));
    for (int j = 0; j < J; ++j) {
        const int parent = fx.drawings.skeleton().parent(j);
        const Vec3 offset = fx.drawings.skeleton().joint(j).offset;
        rest[static_cast<std::size_t>(j)] = (parent < 0 ? Vec3(0.0) : rest[static_cast<std::size_t>(parent)]) + offset;
        const Json& node = g.at("nodes", static_cast<std::size_t>(joints[static_cast<std::size_t>(j)].get<double>()));
        CHECK(node.at("name").get<std::string>() == fx.drawings.skeleton().joint(j).name);
        const Vec3 written = !node.contains("translation")
                                 ? Vec3(0.0)
                                 : Vec3(node["translation"][0].get<double>(), node["translation"][1].get<double>(),
                                        node["translation"][2].get<double>());
        CHECK_VEC3_NEAR(written, offset, 1e-12);
        CHECK(!node.contains("rotation"));  // the BVH rest pose: identity rotations
    }
    for (int j = 0; j < J; ++j) {
        const float* m = ibm.data() + 16 * j;  // column-major: the translation is elements 12..14
        CHECK_VEC3_NEAR(Vec3(m[12], m[13], m[14]), -rest[static_cast<std::size_t>(j)], 1e-5);
        CHECK(m[0] == 1.0f);
        CHECK(m[5] == 1.0f);
        CHECK(m[10] == 1.0f);
        CHECK(m[15] == 1.0f);
    }
    const Json& mesh = g.at("meshes", 0);
    const Json& attributes = mesh.at("primitives")[0].at("attributes");
    const std::vector<float> positions = g.floats(number(attributes, "POSITION"));
    const std::vector<float> weights = g.floats(number(attributes, "WEIGHTS_0"));
    REQUIRE(!positions.empty());
    CHECK(positions.size() % 9 == 0);  // whole triangles
    CHECK(weights.size() / 4 == positions.size() / 3);
    for (std::size_t v = 0; v < weights.size(); v += 4) CHECK(weights[v] + weights[v + 1] + weights[v + 2] + weights[v + 3] == 1.0f);

    const Json& camera = g.at("cameras", 0);
    CHECK(camera.at("type").get<std::string>() == "perspective");
    CHECK(camera.at("perspective").at("yfov").get<double>() == doctest::Approx(40.0 * M_PI / 180.0));
    const auto& cuts = g.json.at("nodes").back().at("extras").at("monaca").at("cuts");
    REQUIRE(cuts.size() == 2);
    CHECK(number(cuts[1], "out_start") == fx.schedule.cuts[1].out_start);
}

TEST_CASE("glTF: .gltf embeds the same buffer as a data URI; bad input is a clear error, never a file") {
    const Fixture fx;
    GltfOptions text;
    text.binary = false;
    const std::string json = format_gltf(fx.schedule, fx.drawings, text);
    const Json j = Json::parse(json);
    const std::string uri = j.at("buffers")[0].at("uri").get<std::string>();
    CHECK(uri.rfind("data:application/octet-stream;base64,", 0) == 0);
    const Glb g(format_gltf(fx.schedule, fx.drawings));
    CHECK(static_cast<std::size_t>(j.at("buffers")[0].at("byteLength").get<double>()) == g.bin.size());
    CHECK((uri.size() - std::strlen("data:application/octet-stream;base64,")) == (g.bin.size() + 2) / 3 * 4);

    const fs::path dir = fs::temp_directory_path() / "monaca_gltf_test";
    fs::remove_all(dir);
    fs::create_directories(dir);
    write_gltf(fx.schedule, fx.drawings, (dir / "a.GLB").string());
    std::ifstream in(dir / "a.GLB", std::ios::binary);
    std::stringstream bytes;
    bytes << in.rdbuf();
    CHECK(bytes.str().substr(0, 4) == "glTF");

    // One frame too few: InputError, and nothing written.
    const Motion short_drawings = fx.drawings.select_frames({0, 1, 2}, 24.0);
    CHECK_THROWS_AS(write_gltf(fx.schedule, short_drawings, (dir / "b.glb").string()), InputError);
    CHECK_THROWS_AS(write_gltf(fx.schedule, fx.drawings, (dir / "c.fbx").string()), SettingsError);
    GltfOptions bad;
    bad.scale = 0.0;
    CHECK_THROWS_AS(format_gltf(fx.schedule, fx.drawings, bad), SettingsError);
    CHECK_THROWS_AS(write_gltf(fx.schedule, fx.drawings, (dir / "missing" / "d.glb").string()), IoError);
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
        (void)e;
        ++files;
    }
    CHECK(files == 1);  // a.GLB alone: no temporary file left behind
    fs::remove_all(dir);
}

TEST_CASE("glTF: scale turns the motion's units into metres everywhere") {
    const Fixture fx;
    GltfOptions cm;
    cm.scale = 0.01;
    const Glb one(format_gltf(fx.schedule, fx.drawings));
    const Glb small(format_gltf(fx.schedule, fx.drawings, cm));
    const auto& a = one.json.at("nodes");
    const auto& b = small.json.at("nodes");
    REQUIRE(a.size() == b.size());
    for (std::size_t n = 0; n < a.size(); ++n) {
        if (!a[n].contains("translation")) continue;
        for (std::size_t k = 0; k < 3; ++k)
            CHECK(b[n].at("translation")[k].get<double>() == doctest::Approx(0.01 * a[n].at("translation")[k].get<double>()));
    }
}

TEST_CASE("schedule_id is the SHA-256 of the schedule file's text") {
    const Fixture fx;
    const std::string id = schedule_id(fx.schedule);
    CHECK(id.size() == 64);
    CHECK(id.find_first_not_of("0123456789abcdef") == std::string::npos);
    Schedule other = fx.schedule;
    other.method = "ds";
    CHECK(schedule_id(other) != id);
    CHECK(schedule_id(parse_schedule(format_schedule(fx.schedule))) == id);
}

TEST_CASE("the digest is SHA-256 (FIPS 180-4 examples: one block, the two-block padding, a million bytes)") {
    using monaca::detail::sha256_hex;
    CHECK(sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    CHECK(sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    CHECK(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
          "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
    CHECK(sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("glTF input: a written asset reads back as the motion it holds, frame by frame") {
    const Fixture fx;
    for (bool binary : {true, false}) {
        GltfOptions o;
        o.binary = binary;
        const Motion back = parse_gltf(format_gltf(fx.schedule, fx.drawings, o), "back.glb");
        CHECK(back.fps() == doctest::Approx(24.0));  // extras.monaca.fps_out
        CHECK(back.skeleton().names() == fx.drawings.skeleton().names());
        CHECK(back.skeleton().parents() == fx.drawings.skeleton().parents());
        REQUIRE(back.num_frames() == fx.schedule.drawings.back().out_frame + 1);
        const Positions got = world_positions(back);
        const Positions want = world_positions(fx.drawings);
        const std::vector<int> shown = fx.schedule.drawing_per_out_frame();
        for (int f = 0; f < back.num_frames(); ++f)
            for (int j = 0; j < back.num_joints(); ++j)
                CHECK_VEC3_NEAR(got.at(f, j), want.at(shown[static_cast<std::size_t>(f)], j), 1e-4);
    }
    GltfReadOptions at48;
    at48.fps = 48.0;
    CHECK(parse_gltf(format_gltf(fx.schedule, fx.drawings), "x", at48).num_frames() ==
          2 * fx.schedule.drawings.back().out_frame + 1);
}

TEST_CASE("glTF input: bad files are clear errors") {
    const Fixture fx;
    CHECK_THROWS_AS(parse_gltf("not json", "a.gltf"), ParseError);
    CHECK_THROWS_AS(parse_gltf("{\"asset\": {\"version\": \"1.0\"}}", "a.gltf"), ParseError);
    CHECK_THROWS_AS(parse_gltf("{\"asset\": {\"version\": \"2.0\"}, \"x\": 1e400}", "a.gltf"), ParseError);  // fuzz_gltf's first find
    CHECK_THROWS_AS(parse_gltf("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": []}", "a.gltf"), ParseError);  // no skin
    std::string glb = format_gltf(fx.schedule, fx.drawings);
    CHECK_THROWS_AS(parse_gltf(glb.substr(0, glb.size() / 2), "half.glb"), ParseError);
    GltfReadOptions o;
    o.fps = -1;
    CHECK_THROWS_AS(parse_gltf(glb, "x", o), SettingsError);
    CHECK_THROWS_AS(read_gltf("/nonexistent/x.glb"), IoError);
    try {
        parse_gltf("{\"asset\": {\"version\": \"2.0\"}}", "named.gltf");
        FAIL("expected ParseError");
    } catch (const ParseError& e) {
        CHECK(std::string(e.what()).find("named.gltf") != std::string::npos);
        CHECK(std::string(e.what()).find("skins[0]") != std::string::npos);
    }
}
