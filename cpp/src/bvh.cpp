#include "monaca/bvh.hpp"

#include "monaca/error.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <unordered_set>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace monaca {
namespace {

// A line-oriented tokenizer: BVH is whitespace separated, but joint names may contain
// spaces ("Bip01 Pelvis") and frame data is one frame per line, so lines are kept.
class Lexer {
public:
    Lexer(const std::string& text, std::string file) : text_(text), file_(std::move(file)) {}

    [[noreturn]] void fail(const std::string& what) const { throw ParseError(file_, line_, what); }
    [[noreturn]] void fail_at(int line, const std::string& what) const { throw ParseError(file_, line, what); }
    int line() const { return line_; }
    const std::string& file() const { return file_; }

    // Next whitespace-separated token; empty at end of text.
    std::string_view next() {
        skip_space();
        const std::size_t start = pos_;
        while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
        return std::string_view(text_).substr(start, pos_ - start);
    }
    std::string_view peek() {
        const std::size_t p = pos_;
        const int l = line_;
        std::string_view t = next();
        pos_ = p;
        line_ = l;
        return t;
    }
    // The rest of the current line, trimmed (for joint names).
    std::string rest_of_line() {
        while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
        const std::size_t start = pos_;
        while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
        std::size_t end = pos_;
        while (end > start && (text_[end - 1] == ' ' || text_[end - 1] == '\t')) --end;
        return text_.substr(start, end - start);
    }
    // Advances to the start of the next non-blank line and returns it (without the line
    // break); returns false at the end of the text.
    bool next_line(std::string_view* out) {
        while (pos_ < text_.size()) {
            const std::size_t start = pos_;
            while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
            std::string_view l = std::string_view(text_).substr(start, pos_ - start);
            const int this_line = line_;
            consume_break();
            bool blank = true;
            for (char c : l)
                if (!is_space(c)) { blank = false; break; }
            if (!blank) {
                *out = l;
                data_line_ = this_line;
                return true;
            }
        }
        return false;
    }
    int data_line() const { return data_line_; }
    // Moves past the end of the current line.
    void finish_line() {
        while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') {
            if (!is_space(text_[pos_])) fail("unexpected text after the header value");
            ++pos_;
        }
        consume_break();
    }

private:
    static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
    void consume_break() {
        if (pos_ < text_.size() && text_[pos_] == '\r') {
            ++pos_;
            if (pos_ < text_.size() && text_[pos_] == '\n') ++pos_;
            ++line_;
        } else if (pos_ < text_.size() && text_[pos_] == '\n') {
            ++pos_;
            ++line_;
        }
    }
    void skip_space() {
        while (pos_ < text_.size() && is_space(text_[pos_])) {
            if (text_[pos_] == '\n' || text_[pos_] == '\r') consume_break();
            else ++pos_;
        }
    }

    const std::string& text_;
    std::string file_;
    std::size_t pos_ = 0;
    int line_ = 1;
    int data_line_ = 0;
};

std::string quoted(std::string_view t) {
    if (t.empty()) return "the end of the file";
    std::string s(t.substr(0, 40));
    for (char& c : s)
        if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
    return "'" + s + (t.size() > 40 ? "...'" : "'");
}

bool parse_double(std::string_view t, double* out) {
    const char* b = t.data();
    const char* e = t.data() + t.size();
    if (b != e && *b == '+') ++b;  // from_chars rejects a leading '+', BVH writers emit it
    auto r = std::from_chars(b, e, *out);
    return r.ec == std::errc() && r.ptr == e;
}

double expect_number(Lexer& lx, const char* what) {
    std::string_view t = lx.next();
    double v = 0.0;
    if (!parse_double(t, &v)) lx.fail(std::string("expected a number for ") + what + ", found " + quoted(t));
    if (!std::isfinite(v)) lx.fail(std::string(what) + " is not finite (" + quoted(t) + ")");
    return v;
}

void expect(Lexer& lx, std::string_view word) {
    std::string_view t = lx.next();
    if (t != word) lx.fail("expected '" + std::string(word) + "', found " + quoted(t));
}

bool channel_from(std::string_view t, Channel* c) {
    static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i)
        if (t == names[i]) { *c = static_cast<Channel>(i); return true; }
    return false;
}

RotationOrder order_from_channels(const std::vector<Channel>& ch) {
    char s[4] = {0, 0, 0, 0};
    int n = 0;
    for (Channel c : ch)
        if (c >= Channel::Xrotation && n < 3) s[n++] = static_cast<char>('X' + (static_cast<int>(c) - 3));
    const std::string o(s);
    if (o == "XYZ") return RotationOrder::XYZ;
    if (o == "XZY") return RotationOrder::XZY;
    if (o == "YXZ") return RotationOrder::YXZ;
    if (o == "YZX") return RotationOrder::YZX;
    if (o == "ZYX") return RotationOrder::ZYX;
    return RotationOrder::ZXY;
}

void parse_joint(Lexer& lx, std::vector<Joint>& joints, int parent, int depth) {
    if (depth > 1000) lx.fail("the hierarchy is nested more than 1000 levels deep");
    if (static_cast<int>(joints.size()) >= BvhLimits::max_joints)
        lx.fail("more than " + std::to_string(BvhLimits::max_joints) + " joints");
    Joint jt;
    jt.parent = parent;
    const int name_line = lx.line();
    jt.name = lx.rest_of_line();
    if (!jt.name.empty() && jt.name.back() == '{') {
        // "JOINT Name {" on one line: the brace belongs to the block.
        jt.name.pop_back();
        while (!jt.name.empty() && (jt.name.back() == ' ' || jt.name.back() == '\t')) jt.name.pop_back();
    } else {
        expect(lx, "{");
    }
    if (jt.name.empty()) lx.fail_at(name_line, "a joint has no name");
    if (jt.name.find('\0') != std::string::npos)  // format_bvh refuses it: no file could hold it for every reader
        lx.fail_at(name_line, "joint name " + quoted(jt.name) + " contains a NUL character");
    if (jt.name.back() == '{')  // "JOINT a{ {": the writer's "JOINT a{" would read back as "a"
        lx.fail_at(name_line, "joint name " + quoted(jt.name) + " ends with '{'");
    for (const Joint& o : joints)
        if (o.name == jt.name) lx.fail_at(name_line, "joint name '" + jt.name + "' is used twice");
    expect(lx, "OFFSET");
    jt.offset.x = expect_number(lx, "OFFSET x");
    jt.offset.y = expect_number(lx, "OFFSET y");
    jt.offset.z = expect_number(lx, "OFFSET z");
    if (lx.peek() == "CHANNELS") {
        lx.next();
        std::string_view t = lx.next();
        double n = 0;
        if (!parse_double(t, &n) || n != std::floor(n) || n < 0 || n > 6)
            lx.fail("expected a channel count from 0 to 6 after CHANNELS, found " + quoted(t));
        int rotations = 0;
        for (int i = 0; i < static_cast<int>(n); ++i) {
            std::string_view ct = lx.next();
            Channel c;
            if (!channel_from(ct, &c))
                lx.fail("joint '" + jt.name + "' declares " + std::to_string(static_cast<int>(n)) +
                        " channels but channel " + std::to_string(i + 1) + " is " + quoted(ct) +
                        " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)");
            if (std::find(jt.channels.begin(), jt.channels.end(), c) != jt.channels.end())
                lx.fail("joint '" + jt.name + "': channel " + std::string(to_string(c)) + " is repeated");
            if (c >= Channel::Xrotation) ++rotations;
            jt.channels.push_back(c);
        }
        if (rotations != 0 && rotations != 3)
            lx.fail("joint '" + jt.name + "' has " + std::to_string(rotations) +
                    " rotation channels; 0 or 3 are supported");
        jt.rotation_order = order_from_channels(jt.channels);
    }
    const int index = static_cast<int>(joints.size());
    joints.push_back(jt);
    for (;;) {
        std::string_view t = lx.next();
        if (t == "}") return;
        if (t == "JOINT") {
            parse_joint(lx, joints, index, depth + 1);
        } else if (t == "End") {
            expect(lx, "Site");
            expect(lx, "{");
            expect(lx, "OFFSET");
            Vec3 e;
            e.x = expect_number(lx, "End Site OFFSET x");
            e.y = expect_number(lx, "End Site OFFSET y");
            e.z = expect_number(lx, "End Site OFFSET z");
            expect(lx, "}");
            joints[static_cast<std::size_t>(index)].end_site = e;
        } else if (t.empty()) {
            lx.fail("the file ends inside joint '" + jt.name + "' (missing '}')");
        } else if (t == "MOTION" || t == "ROOT") {
            lx.fail("expected '}' to close joint '" + jt.name + "' before " + quoted(t));
        } else {
            lx.fail("expected JOINT, End Site or '}' in joint '" + jt.name + "', found " + quoted(t));
        }
    }
}

// The lowest joint height over a sample of frames, relative to the height of the character:
// the "feet on the floor" measure the Auto convention compares.
double floor_gap(const Motion& m) {
    const int F = m.num_frames();
    const int step = std::max(1, F / 200);
    std::vector<int> frames;
    for (int f = 0; f < F; f += step) frames.push_back(f);
    Positions p = world_positions(m.select_frames(frames, m.fps()));
    double lo = 1e300;
    for (const Vec3& v : p.data) lo = std::min(lo, v.y);
    const double h = character_height(p);
    return h > 0 ? std::abs(lo) / h : std::abs(lo);
}

// BVH stores the frame time rounded ("0.0333333", "0.008333"), so 1 / frame_time is a hair
// off the rate the capture was made at. Resampling 30 -> 120 fps must put source frame k on
// working frame 4k exactly (spec §6), so a rate within 1e-4 (relative) of a whole number,
// or of an NTSC rate (24, 30, 60 × 1000/1001), is taken to be that rate.
double nominal_fps(double frame_time) {
    const double fps = 1.0 / frame_time;
    const double whole = std::round(fps);
    if (whole >= 1.0 && std::abs(fps - whole) <= 1e-4 * fps) return whole;
    for (double base : {24.0, 30.0, 60.0, 120.0}) {
        const double ntsc = base * 1000.0 / 1001.0;
        if (std::abs(fps - ntsc) <= 1e-4 * fps) return ntsc;
    }
    return fps;
}

}  // namespace

Motion parse_bvh(const std::string& text, const std::string& source_name, const BvhReadOptions& options) {
    Lexer lx(text, source_name);
    std::string_view t = lx.next();
    if (t.empty()) lx.fail("the file is empty (expected HIERARCHY)");
    if (t != "HIERARCHY") lx.fail("expected HIERARCHY at the start of a BVH file, found " + quoted(t));
    std::vector<Joint> joints;
    t = lx.next();
    if (t != "ROOT") lx.fail("expected ROOT after HIERARCHY, found " + quoted(t));
    for (;;) {
        parse_joint(lx, joints, -1, 0);
        t = lx.next();
        if (t == "ROOT") continue;
        if (t == "MOTION") break;
        if (t == "}") lx.fail("unbalanced '}': more closing braces than joints");
        if (t.empty()) lx.fail("the file ends before the MOTION section");
        lx.fail("expected MOTION after the hierarchy, found " + quoted(t));
    }
    // Multiple ROOTs are allowed by the format; parents stay -1 and order stays depth-first.
    expect(lx, "Frames:");
    std::string_view ft = lx.next();
    double frames_d = 0;
    if (!parse_double(ft, &frames_d) || frames_d != std::floor(frames_d))
        lx.fail("expected a whole number of frames after 'Frames:', found " + quoted(ft));
    if (frames_d < 1) lx.fail("'Frames: " + std::string(ft) + "': a motion needs at least one frame");
    if (frames_d > static_cast<double>(BvhLimits::max_frames))
        lx.fail("'Frames: " + std::string(ft) + "' is more than the limit of " +
                std::to_string(BvhLimits::max_frames) + " frames");
    const int F = static_cast<int>(frames_d);
    expect(lx, "Frame");
    expect(lx, "Time:");
    std::string_view tt = lx.next();
    double frame_time = 0;
    if (!parse_double(tt, &frame_time) || !std::isfinite(frame_time))
        lx.fail("expected a number of seconds after 'Frame Time:', found " + quoted(tt));
    if (!(frame_time > 0.0)) lx.fail("'Frame Time: " + std::string(tt) + "' must be greater than 0");
    if (frame_time > 1e4 || 1.0 / frame_time > 1e4)
        lx.fail("'Frame Time: " + std::string(tt) + "' is outside the supported 1e-4 to 1e4 seconds");
    lx.finish_line();

    Skeleton skeleton(joints);
    const int J = skeleton.num_joints();
    const int C = skeleton.num_channels();
    if (static_cast<long long>(F) * C > BvhLimits::max_values)
        lx.fail("the motion has more than " + std::to_string(BvhLimits::max_values) + " values");
    if (static_cast<long long>(F) * J > BvhLimits::max_frame_joints)
        lx.fail("the motion has " + std::to_string(F) + " frames × " + std::to_string(J) + " joints = " +
                std::to_string(static_cast<long long>(F) * J) + ", more than the supported " +
                std::to_string(BvhLimits::max_frame_joints) + " (about 7 GB to convert)");
    std::vector<int> translated;
    for (int j = 0; j < J; ++j)
        if (skeleton.joint(j).has_position_channels()) translated.push_back(j);

    // Channels are read as raw values first; the translation convention is applied after.
    // Memory follows the data present, not the header's claim: every value takes at least
    // two bytes of text (a digit and a separator), so the text bounds the reservation.
    std::vector<double> raw;
    raw.reserve(std::min(static_cast<std::size_t>(F) * static_cast<std::size_t>(C), text.size() / 2 + 1));
    std::string_view line;
    for (int f = 0; f < F; ++f) {
        if (!lx.next_line(&line))
            throw ParseError(source_name, lx.line(),
                             "'Frames: " + std::to_string(F) + "' but the data ends after " +
                                 std::to_string(f) + " frames");
        raw.resize(raw.size() + static_cast<std::size_t>(C));
        double* out = raw.data() + static_cast<std::size_t>(f) * C;
        std::size_t p = 0;
        int n = 0;
        while (p < line.size()) {
            while (p < line.size() && (line[p] == ' ' || line[p] == '\t')) ++p;
            if (p >= line.size()) break;
            std::size_t e = p;
            while (e < line.size() && line[e] != ' ' && line[e] != '\t') ++e;
            std::string_view tok = line.substr(p, e - p);
            if (n >= C)
                throw ParseError(source_name, lx.data_line(),
                                 "frame " + std::to_string(f) + " has more than the " + std::to_string(C) +
                                     " values the hierarchy declares");
            double v;
            if (!parse_double(tok, &v))
                throw ParseError(source_name, lx.data_line(),
                                 "frame " + std::to_string(f) + ", value " + std::to_string(n + 1) +
                                     ": expected a number, found " + quoted(tok));
            if (!std::isfinite(v))
                throw ParseError(source_name, lx.data_line(),
                                 "frame " + std::to_string(f) + ", value " + std::to_string(n + 1) +
                                     " is not finite (" + quoted(tok) + ")");
            out[n++] = v;
            p = e;
        }
        if (n < C)
            throw ParseError(source_name, lx.data_line(),
                             "frame " + std::to_string(f) + " has " + std::to_string(n) + " values, the hierarchy declares " +
                                 std::to_string(C) + " channels");
    }

    const int T = static_cast<int>(translated.size());
    Rotations rot(F, J, Quat(1.0, 0.0, 0.0, 0.0));
    Positions chan(F, T, Vec3(0.0));
    std::vector<std::array<int, 3>> pos_col(static_cast<std::size_t>(J), {-1, -1, -1});
    {
        int col = 0;
        for (int j = 0; j < J; ++j) {
            const Joint& jt = skeleton.joint(j);
            int rot_cols[3];
            int nr = 0;
            for (Channel c : jt.channels) {
                if (c <= Channel::Zposition) pos_col[static_cast<std::size_t>(j)][static_cast<int>(c)] = col;
                else rot_cols[nr++] = col;
                ++col;
            }
            const int s = T > 0 ? static_cast<int>(std::lower_bound(translated.begin(), translated.end(), j) - translated.begin()) : 0;
            for (int f = 0; f < F; ++f) {
                const double* row = raw.data() + static_cast<std::size_t>(f) * C;
                if (nr == 3) {
                    const double deg[3] = {row[rot_cols[0]], row[rot_cols[1]], row[rot_cols[2]]};
                    rot.at(f, j) = euler_to_quat(jt.rotation_order, deg);
                }
                if (jt.has_position_channels()) {
                    Vec3 v(0.0);
                    for (int a = 0; a < 3; ++a) {
                        const int pc = pos_col[static_cast<std::size_t>(j)][a];
                        v[a] = pc >= 0 ? row[pc] : std::nan("");  // NaN marks "no channel"
                    }
                    chan.at(f, s) = v;
                }
            }
        }
    }
    auto build = [&](RootConvention conv) {
        Positions tr(F, T);
        for (int s = 0; s < T; ++s) {
            const Vec3& off = skeleton.joint(translated[static_cast<std::size_t>(s)]).offset;
            for (int f = 0; f < F; ++f) {
                const Vec3& c = chan.at(f, s);
                Vec3 v;
                for (int a = 0; a < 3; ++a) {
                    // A missing component keeps the rest offset under both conventions.
                    if (std::isnan(c[a])) v[a] = off[a];
                    else v[a] = conv == RootConvention::Replace ? c[a] : off[a] + c[a];
                }
                tr.at(f, s) = v;
            }
        }
        return Motion(skeleton, nominal_fps(frame_time), rot, translated, std::move(tr), conv);
    };
    if (options.convention == RootConventionChoice::Replace) return build(RootConvention::Replace);
    if (options.convention == RootConventionChoice::Add) return build(RootConvention::Add);
    bool offsets_matter = false;
    for (int j : translated)
        if (glm::length(skeleton.joint(j).offset) > 0.0) offsets_matter = true;
    Motion replace = build(RootConvention::Replace);
    if (!offsets_matter) return replace;
    Motion add = build(RootConvention::Add);
    return floor_gap(add) < floor_gap(replace) ? add : replace;
}

Motion read_bvh(const std::string& path, const BvhReadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path + ": cannot open the file (" + std::strerror(errno) + ")");
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in.bad()) throw IoError(path + ": cannot read the file");
    return parse_bvh(ss.str(), path, options);
}

namespace {

// Writes v in fixed notation with 6 decimals at p (at most 330 chars); returns the end.
char* write_number(char* p, double v) {
    if (std::abs(v) < 5e-7) v = 0.0;  // no "-0.000000"
    // Fast path, the same text as to_chars below: v·1e6 carries one rounding (relative
    // 2^-53: under 1.2e-5 of a unit for |v| < 1e5, i.e. degrees and centimetres), so unless
    // its fraction lies within 1e-4 of a half its nearest integer is the correctly rounded
    // sixth decimal. An hour's BVH holds ten million numbers, and to_chars' exact fixed
    // notation is several times slower.
    const double scaled = v * 1e6;
    if (std::abs(v) < 1e5) {
        const double whole = std::floor(scaled), frac = scaled - whole;
        if (std::abs(frac - 0.5) > 1e-4) {
            const long long q = static_cast<long long>(whole) + (frac > 0.5 ? 1 : 0);
            char buf[32];
            char* e = buf + sizeof buf;
            char* b = e;
            const bool negative = q < 0;
            unsigned long long u = negative ? 0ull - static_cast<unsigned long long>(q) : static_cast<unsigned long long>(q);
            for (int d = 0; d < 6; ++d) {
                *--b = static_cast<char>('0' + u % 10);
                u /= 10;
            }
            *--b = '.';
            do {
                *--b = static_cast<char>('0' + u % 10);
                u /= 10;
            } while (u != 0);
            if (negative) *--b = '-';
            std::memcpy(p, b, static_cast<std::size_t>(e - b));
            return p + (e - b);
        }
    }
    // fixed notation of the largest double: 309 digits, sign, point, 6 decimals
    return std::to_chars(p, p + 330, v, std::chars_format::fixed, 6).ptr;
}

void append_number(std::string& out, double v) {
    char buf[336];
    out.append(buf, write_number(buf, v));
}

void write_joint(std::string& out, const Skeleton& sk, int j, int depth, std::vector<int>& order) {
    order.push_back(j);
    const Joint& jt = sk.joint(j);
    const std::string ind(static_cast<std::size_t>(depth), '\t');
    out += ind + (jt.parent < 0 ? "ROOT " : "JOINT ") + jt.name + "\n" + ind + "{\n";
    out += ind + "\tOFFSET ";
    append_number(out, jt.offset.x); out += ' ';
    append_number(out, jt.offset.y); out += ' ';
    append_number(out, jt.offset.z); out += '\n';
    out += ind + "\tCHANNELS " + std::to_string(jt.channels.size());
    for (Channel c : jt.channels) { out += ' '; out += to_string(c); }
    out += '\n';
    for (int c = j + 1; c < sk.num_joints(); ++c)
        if (sk.parent(c) == j) write_joint(out, sk, c, depth + 1, order);
    if (jt.end_site) {
        out += ind + "\tEnd Site\n" + ind + "\t{\n" + ind + "\t\tOFFSET ";
        append_number(out, jt.end_site->x); out += ' ';
        append_number(out, jt.end_site->y); out += ' ';
        append_number(out, jt.end_site->z); out += '\n';
        out += ind + "\t}\n";
    }
    out += ind + "}\n";
}

}  // namespace

std::string format_bvh(const Motion& motion) {
    const Skeleton& sk = motion.skeleton();
    const int F = motion.num_frames(), J = sk.num_joints();
    // A name is the rest of its "JOINT" line, trimmed, and "{" may follow it on that line:
    // names a host allows but that would read back as another name (or not at all) are
    // refused before anything is written, so a file is never one the reader rejects.
    for (int j = 0; j < J; ++j) {
        const std::string& n = sk.joint(j).name;
        const char* why = nullptr;
        if (n.find_first_of("\n\r") != std::string::npos) why = "contains a line break";
        else if (n.find('\0') != std::string::npos) why = "contains a NUL character";
        else if (n.front() == ' ' || n.front() == '\t' || n.back() == ' ' || n.back() == '\t')
            why = "starts or ends with a blank";
        else if (n.back() == '{') why = "ends with '{'";
        if (why)
            throw InputError("joint " + std::to_string(j) + " " + quoted(n) + ": the name " + why +
                             ", which a BVH file cannot hold so that it reads back; rename the joint");
    }
    std::string out;
    out.reserve(static_cast<std::size_t>(F) * static_cast<std::size_t>(sk.num_channels()) * 11 + 4096);
    out += "HIERARCHY\n";
    // parent < child does not imply pre-order, and the frame values must follow the order
    // in which the hierarchy is written, so that order is recorded here.
    std::vector<int> order;
    order.reserve(static_cast<std::size_t>(J));
    for (int j = 0; j < J; ++j)
        if (sk.parent(j) < 0) write_joint(out, sk, j, 0, order);
    out += "MOTION\nFrames: " + std::to_string(F) + "\nFrame Time: ";
    char buf[64];
    auto r = std::to_chars(buf, buf + sizeof buf, 1.0 / motion.fps(), std::chars_format::fixed, 8);
    out.append(buf, r.ptr);
    out += '\n';
    // Euler angles are unwrapped frame to frame (±360°) so players that interpolate between
    // frames do not spin; the pose is unchanged. The angles (trigonometry) and the text (the
    // bulk: an hour is 80 MB) are made for ranges of frames on all CPUs; only the unwrapping,
    // which carries from frame to frame, runs in order. The text is the same as one pass's.
    std::vector<int> rotated;  // joints with rotation channels, in `order`
    for (int j : order)
        if (sk.joint(j).has_rotation_channels()) rotated.push_back(j);
    const std::size_t R = rotated.size();
    std::vector<std::array<double, 3>> euler(static_cast<std::size_t>(F) * R);
    const int threads = F >= 20000 ? 0 : 1;  // short clips: not worth a thread
    detail::parallel_chunks(F, threads, 4096, [&](int first, int last) {
        for (int f = first; f < last; ++f)
            for (std::size_t r = 0; r < R; ++r) {
                const int j = rotated[r];
                quat_to_euler(sk.joint(j).rotation_order, motion.rotations().at(f, j), euler[static_cast<std::size_t>(f) * R + r].data());
            }
    });
    for (int f = 1; f < F; ++f)
        for (std::size_t r = 0; r < R; ++r) {
            std::array<double, 3>& deg = euler[static_cast<std::size_t>(f) * R + r];
            const std::array<double, 3>& p = euler[static_cast<std::size_t>(f - 1) * R + r];
            for (int a = 0; a < 3; ++a) deg[a] += 360.0 * std::round((p[a] - deg[a]) / 360.0);
        }
    const int chunks = threads == 1 ? 1 : std::max(1, std::min(64, F / 4096));
    std::vector<std::string> text(static_cast<std::size_t>(chunks));
    detail::parallel_for(chunks, threads, [&](int c) {
        const int first = static_cast<int>(static_cast<long long>(F) * c / chunks);
        const int last = static_cast<int>(static_cast<long long>(F) * (c + 1) / chunks);
        std::string& t = text[static_cast<std::size_t>(c)];
        t.reserve(static_cast<std::size_t>(last - first) * static_cast<std::size_t>(sk.num_channels()) * 11);
        std::vector<char> line(static_cast<std::size_t>(sk.num_channels()) * 332 + 1);  // a frame's line
        for (int f = first; f < last; ++f) {
            char* p = line.data();
            bool first_value = true;
            std::size_t r = 0;
            for (int j : order) {
                const Joint& jt = sk.joint(j);
                if (jt.channels.empty()) continue;
                const double* deg = jt.has_rotation_channels() ? euler[static_cast<std::size_t>(f) * R + r++].data() : nullptr;
                const Vec3 tr = motion.local_translation(f, j);
                int r_i = 0;
                for (Channel ch : jt.channels) {
                    if (!first_value) *p++ = ' ';
                    first_value = false;
                    p = write_number(p, ch <= Channel::Zposition ? tr[static_cast<int>(ch)] : deg[r_i++]);
                }
            }
            *p++ = '\n';
            t.append(line.data(), p);
        }
    });
    for (const std::string& t : text) out += t;
    return out;
}

void write_file_atomic(const std::string& path, const std::string& contents) {
    std::string tmpl = path + ".tmp-XXXXXX";
    std::vector<char> name(tmpl.begin(), tmpl.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0) throw IoError(path + ": cannot create a temporary file beside it (" + std::strerror(errno) + ")");
    const char* p = contents.data();
    std::size_t left = contents.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            const int e = errno;
            ::close(fd);
            ::unlink(name.data());
            throw IoError(path + ": cannot write (" + std::strerror(e) + ")");
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
    ::fchmod(fd, 0644);
    if (::close(fd) != 0) {
        const int e = errno;
        ::unlink(name.data());
        throw IoError(path + ": cannot write (" + std::strerror(e) + ")");
    }
    if (std::rename(name.data(), path.c_str()) != 0) {
        const int e = errno;
        ::unlink(name.data());
        throw IoError(path + ": cannot replace the file (" + std::strerror(e) + ")");
    }
}

void write_bvh(const Motion& motion, const std::string& path) {
    write_file_atomic(path, format_bvh(motion));
}

}  // namespace monaca
