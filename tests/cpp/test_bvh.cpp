#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
#include "test_helpers.hpp"

#include <algorithm>
#include <filesystem>
#include <charconv>
#include <fstream>
#include <random>

using namespace monaca;
namespace fs = std::filesystem;

static double max_diff(const Positions& a, const Positions& b) {
    REQUIRE(a.data.size() == b.data.size());
    double m = 0;
    for (std::size_t i = 0; i < a.data.size(); ++i) m = std::max(m, glm::length(a.data[i] - b.data[i]));
    return m;
}

TEST_CASE("BVH parses hierarchy, channels and frames") {
    Motion m = parse_bvh(monaca_test::small_bvh(3));
    CHECK(m.num_joints() == 15);
    CHECK(m.num_frames() == 3);
    CHECK(m.fps() == doctest::Approx(120.0));
    CHECK(m.skeleton().joint(2).name == "Head");
    CHECK(m.skeleton().joint(2).end_site.has_value());
    CHECK(m.skeleton().parent(3) == 1);
    CHECK(m.translated_joints() == std::vector<int>{0});
    CHECK_VEC3_NEAR(m.local_translation(2, 0), Vec3(2, 20, 0), 1e-12);
}

TEST_CASE("BVH accepts CRLF, tabs, scientific notation, a leading plus and names with spaces") {
    std::string text = monaca_test::small_bvh(2);
    Motion ref = parse_bvh(text);
    std::string crlf;
    for (char c : text) {
        if (c == '\n') crlf += "\r\n";
        else crlf += c;
    }
    CHECK(max_diff(world_positions(parse_bvh(crlf)), world_positions(ref)) < 1e-12);
    std::string tabs = text;
    for (char& c : tabs)
        if (c == ' ') c = '\t';
    // "Frame\tTime:" is still two words.
    CHECK(max_diff(world_positions(parse_bvh(tabs)), world_positions(ref)) < 1e-12);
    std::string sci = text;
    sci.replace(sci.find("OFFSET 0 10 0"), 13, "OFFSET 0e0 1.0E+1 +0");
    CHECK(max_diff(world_positions(parse_bvh(sci)), world_positions(ref)) < 1e-12);
    std::string spaced = text;
    spaced.replace(spaced.find("JOINT Spine"), 11, "JOINT Bip01 Spine");
    CHECK(parse_bvh(spaced).skeleton().joint(1).name == "Bip01 Spine");
}

TEST_CASE("format_bvh round-trips world positions for every rotation order") {
    for (const char* order : {"Xrotation Yrotation Zrotation", "Xrotation Zrotation Yrotation",
                              "Yrotation Xrotation Zrotation", "Yrotation Zrotation Xrotation",
                              "Zrotation Xrotation Yrotation", "Zrotation Yrotation Xrotation"}) {
        CAPTURE(order);
        Motion m = parse_bvh(monaca_test::small_bvh(4, order));
        Motion back = parse_bvh(format_bvh(m));
        CHECK(back.skeleton().names() == m.skeleton().names());
        CHECK(max_diff(world_positions(back), world_positions(m)) < 1e-5);
    }
}

TEST_CASE("BVH errors carry the file, the line and what was expected") {
    const std::string good = monaca_test::small_bvh(2);
    auto line_of = [](const std::string& text) -> int {
        try {
            parse_bvh(text, "x.bvh");
        } catch (const ParseError& e) {
            CHECK(std::string(e.what()).rfind("x.bvh:", 0) == 0);
            return e.line();
        }
        return -1;
    };
    CHECK(line_of("") == 1);
    CHECK(line_of("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0\n") == 5);  // OFFSET y missing -> at end
    std::string bad_value = good;
    bad_value.replace(bad_value.rfind("20 0"), 4, "20 abc");
    const int data_line = static_cast<int>(std::count(good.begin(), good.end(), '\n'));
    CHECK(line_of(bad_value) == data_line);
    std::string short_frames = good;
    short_frames.replace(short_frames.find("Frames: 2"), 9, "Frames: 5");
    CHECK(line_of(short_frames) > 0);
}

TEST_CASE("the Auto convention adds position channels to the OFFSET when that puts the feet on the floor") {
    // Hips OFFSET y = 20 with a channel of ~0: replacing would sink the feet 20 units below the
    // floor, adding keeps them on it (the Character Creator files of ../shared/mocap).
    std::string text = monaca_test::small_bvh(2);
    text.replace(text.find("OFFSET 0 0 0"), 12, "OFFSET 0 20 0");
    for (std::size_t p = text.find(" 20 0 "); p != std::string::npos; p = text.find(" 20 0 ", p + 1))
        text.replace(p, 6, " 0.5 0 ");
    Motion add = parse_bvh(text);
    CHECK(add.convention() == RootConvention::Add);
    Motion rep = parse_bvh(text, "t", BvhReadOptions{RootConventionChoice::Replace});
    CHECK(rep.convention() == RootConvention::Replace);
    CHECK(add.local_translation(0, 0).y == doctest::Approx(20.5));
    CHECK(rep.local_translation(0, 0).y == doctest::Approx(0.5));
    // Written files hold the whole translation (Replace), and Auto reads them back unchanged.
    Motion back = parse_bvh(format_bvh(add));
    CHECK(back.convention() == RootConvention::Replace);
    CHECK(max_diff(world_positions(back), world_positions(add)) < 1e-5);
}

TEST_CASE("write_bvh is atomic and reports unwritable paths") {
    Motion m = parse_bvh(monaca_test::small_bvh(2));
    const fs::path dir = fs::temp_directory_path() / "monaca_test_bvh";
    fs::create_directories(dir);
    const fs::path out = dir / "out.bvh";
    write_bvh(m, out.string());
    CHECK(fs::exists(out));
    std::ifstream in(out);
    std::string first;
    std::getline(in, first);
    CHECK(first == "HIERARCHY");
    CHECK_THROWS_AS(write_bvh(m, (dir / "missing" / "x.bvh").string()), IoError);
    for (const auto& e : fs::directory_iterator(dir))
        CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
    fs::remove_all(dir);
    CHECK_THROWS_AS(read_bvh((dir / "nope.bvh").string()), IoError);
}

TEST_CASE("numbers are written as to_chars' correctly rounded fixed notation, 6 decimals") {
    // format_bvh's fast formatter must give the exact text: random values over the ranges a
    // BVH holds, the halfway cases of the sixth decimal, and values beyond the fast path.
    std::mt19937_64 rng(7);
    std::vector<double> values = {0.0, 1.0, -1.0, 0.5e-6, -0.5e-6, 1.5e-6, -1.5e-6, 2.5e-6, 0.0000015, 123.4565,
                                  99999.9999995, -99999.9999995, 1e5, 1e9, -3.25e7, 359.9999995};
    std::uniform_real_distribution<double> angle(-720.0, 720.0), small(-1e-3, 1e-3), big(-2e5, 2e5);
    for (int i = 0; i < 25000; ++i) values.push_back(i % 3 == 0 ? angle(rng) : i % 3 == 1 ? small(rng) : big(rng));
    for (int i = -2000; i <= 2000; ++i) values.push_back((i + 0.5) * 1e-6);  // exact-looking halves
    for (double v : values) {
        Motion m = parse_bvh(monaca_test::small_bvh(1));
        std::vector<Joint> joints = m.skeleton().joints();
        joints.front().offset = Vec3(v, 0.0, 0.0);
        const Motion w(Skeleton(joints), m.fps(), m.rotations(), m.translated_joints(), m.translations(), m.convention());
        const std::string text = format_bvh(w);
        const std::size_t at = text.find("OFFSET ") + 7;
        const std::string got = text.substr(at, text.find(' ', at) - at);
        double x = std::abs(v) < 5e-7 ? 0.0 : v;
        char buf[400];
        const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::fixed, 6);
        REQUIRE_MESSAGE(got == std::string(buf, r.ptr), v);
    }
}

TEST_CASE("format_bvh refuses joint names that would not read back, and writes nothing") {
    const Motion m = parse_bvh(monaca_test::small_bvh(2));
    const fs::path dir = fs::temp_directory_path() / "monaca_test_bvh_names";
    fs::create_directories(dir);
    for (const std::string bad : {std::string("Left\nArm"), std::string("Arm\r"), std::string(" Arm"),
                                  std::string("Arm\t"), std::string("Arm{"), std::string("A\0rm", 4)}) {
        std::vector<Joint> joints = m.skeleton().joints();
        joints.back().name = bad;
        const Motion renamed(Skeleton(joints), m.fps(), m.rotations(), m.translated_joints(), m.translations(),
                             m.convention());
        CAPTURE(bad);
        CHECK_THROWS_WITH_AS(format_bvh(renamed), doctest::Contains("rename the joint"), InputError);
        CHECK_THROWS_AS(write_bvh(renamed, (dir / "x.bvh").string()), InputError);
        CHECK_FALSE(fs::exists(dir / "x.bvh"));
    }
    // The reader refuses a NUL in a name too (it would otherwise read what no writer writes).
    std::string nul = monaca_test::small_bvh(2);
    const std::size_t at = nul.find("JOINT ") + 7;
    nul.insert(at, std::string(1, '\0'));
    CHECK_THROWS_WITH_AS(parse_bvh(nul), doctest::Contains("NUL"), ParseError);
    // Inner blanks and other characters are fine and read back as they are.
    std::vector<Joint> joints = m.skeleton().joints();
    joints.back().name = "CC_Base L Hand (2)";
    const Motion spaced(Skeleton(joints), m.fps(), m.rotations(), m.translated_joints(), m.translations(),
                        m.convention());
    CHECK(parse_bvh(format_bvh(spaced)).skeleton().joints().back().name == "CC_Base L Hand (2)");
    fs::remove_all(dir);
}

TEST_CASE("every shared capture reads and round-trips") {
    const fs::path root(MONACA_SHARED_MOCAP);
    if (!fs::exists(root)) {
        MESSAGE("../shared/mocap not present; skipped");
        return;
    }
    int n = 0;
    for (const auto& e : fs::recursive_directory_iterator(root)) {
        if (e.path().extension() != ".bvh") continue;
        CAPTURE(e.path().string());
        Motion m = read_bvh(e.path().string());
        Positions p = world_positions(m);
        const double h = character_height(p);
        CHECK(h > 0);
        Motion back = parse_bvh(format_bvh(m), "round-trip");
        CHECK(max_diff(world_positions(back), p) < 1e-6 * h);
        ++n;
    }
    CHECK(n == 11);
}
