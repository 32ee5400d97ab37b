#include "json_text.hpp"

#include "monaca/error.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <variant>
#include <vector>

namespace monaca::detail {

namespace {

// nlohmann's SAX events carry no position. Its lexer reads the text through this iterator,
// which leaves where it has read up to in `*seen`; an event's line is then the line of the
// last character read. A number is recognized only on the character after it, so for
// numbers that one is left out.
struct Tracked {
    using iterator_category = std::input_iterator_tag;
    using value_type = char;
    using difference_type = std::ptrdiff_t;
    using pointer = const char*;
    using reference = const char&;

    const char* p = nullptr;
    const char** seen = nullptr;

    reference operator*() const { return *p; }
    Tracked& operator++() {
        *seen = ++p;
        return *this;
    }
    Tracked operator++(int) {
        Tracked old = *this;
        ++*this;
        return old;
    }
    bool operator==(const Tracked& o) const { return p == o.p; }
    bool operator!=(const Tracked& o) const { return p != o.p; }
};

constexpr int kMaxDepth = 256;

// Lines counted as the read position moves forward (events come in text order).
class LineCounter {
public:
    explicit LineCounter(const std::string& text) : begin_(text.data()), seen_(text.data()), counted_(text.data()) {}

    const char** seen() { return &seen_; }
    Tracked begin() { return Tracked{begin_, &seen_}; }
    Tracked end(const std::string& text) { return Tracked{text.data() + text.size(), &seen_}; }

    /// The line of the last character read (`lookahead`: of the one before it, unless the
    /// text ended on the number).
    int line(bool lookahead = false) {
        const char* at = seen_ - 1;
        if (lookahead && at > begin_ && std::string("0123456789.eE+-").find(*at) == std::string::npos) --at;
        at = std::max(begin_, at);
        if (at < counted_) {
            counted_ = begin_;
            line_ = 1;
        }
        line_ += static_cast<int>(std::count(counted_, at, '\n'));
        counted_ = at;
        return line_;
    }

private:
    const char* begin_;
    const char* seen_;
    const char* counted_;
    int line_ = 1;
};

[[noreturn]] void syntax_error(const std::string& text, const std::string& name, const nlohmann::json::exception& ex,
                               std::size_t byte) {
    // nlohmann counts the offending character's byte (1-based); a line and a column read better.
    const std::size_t at = std::min(byte > 0 ? byte - 1 : 0, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    const std::size_t nl = at == 0 ? std::string::npos : text.rfind('\n', at - 1);
    const std::size_t column = nl == std::string::npos ? at + 1 : at - nl;
    // "[json.exception.parse_error.101] parse error at line 1, column 6: syntax error …": the
    // part after the position (an out_of_range error, a number overflow, has no position).
    std::string what = ex.what();
    const std::size_t col = what.find("column ");
    if (col != std::string::npos && what.find(": ", col) != std::string::npos) what = what.substr(what.find(": ", col) + 2);
    else if (what.rfind("[json.exception.", 0) == 0 && what.find("] ") != std::string::npos) what = what.substr(what.find("] ") + 2);
    throw ParseError(name, line, "column " + std::to_string(column) + ": " + what);
}

// Builds the document as nlohmann's own DOM parser does, with the checks it leaves out.
class Builder : public nlohmann::json_sax<Json> {
public:
    Builder(const std::string& text, const std::string& name, LineCounter& lines)
        : text_(text), name_(name), lines_(lines) {}

    Json take() { return std::move(root_); }

    bool null() override { return place(Json(nullptr)); }
    bool boolean(bool v) override { return place(Json(v)); }
    bool number_integer(number_integer_t v) override { return place(Json(v)); }
    bool number_unsigned(number_unsigned_t v) override { return place(Json(v)); }
    bool number_float(number_float_t v, const string_t& s) override {
        if (!std::isfinite(v)) fail(lines_.line(true), "the number " + s.substr(0, 40) + " is outside the range of a double");
        return place(Json(v));
    }
    bool string(string_t& v) override { return place(Json(std::move(v))); }
    bool binary(binary_t&) override { return place(Json(nullptr)); }  // not produced by text
    bool start_object(std::size_t) override { return open(Json::object()); }
    bool key(string_t& k) override {
        if (stack_.back()->contains(k)) fail(lines_.line(), "key \"" + k + "\" appears twice");
        key_ = std::move(k);
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override { return open(Json::array()); }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t byte, const std::string&, const nlohmann::json::exception& ex) override {
        syntax_error(text_, name_, ex, byte);
    }

private:
    [[noreturn]] void fail(int line, const std::string& what) const { throw ParseError(name_, line, what); }

    Json* put(Json v) {
        if (stack_.empty()) {
            root_ = std::move(v);
            return &root_;
        }
        Json& top = *stack_.back();
        if (top.is_array()) {
            top.push_back(std::move(v));
            return &top.back();
        }
        Json& slot = top[key_];
        slot = std::move(v);
        return &slot;
    }
    bool place(Json v) {
        put(std::move(v));
        return true;
    }
    bool open(Json v) {
        if (static_cast<int>(stack_.size()) >= kMaxDepth)
            fail(lines_.line(), "JSON nested more than " + std::to_string(kMaxDepth) + " levels deep");
        // A container's parent takes no element while the container is open, so the pointer holds.
        stack_.push_back(put(std::move(v)));
        return true;
    }
    bool close() {
        stack_.pop_back();
        return true;
    }

    const std::string& text_;
    const std::string& name_;
    LineCounter& lines_;
    Json root_;
    std::vector<Json*> stack_;
    std::string key_;
};

// A reader's field name as a path: "intervals[1].koma" -> "intervals", 1, "koma".
using Step = std::variant<std::string, std::size_t>;

std::vector<Step> steps_of(const std::string& field) {
    std::vector<Step> out;
    std::string name;
    auto flush = [&] {
        if (!name.empty()) out.emplace_back(name);
        name.clear();
    };
    for (std::size_t i = 0; i < field.size(); ++i) {
        const char c = field[i];
        if (c == '.') {
            flush();
        } else if (c == '[') {
            flush();
            std::size_t n = 0;
            while (++i < field.size() && field[i] >= '0' && field[i] <= '9') n = n * 10 + static_cast<std::size_t>(field[i] - '0');
            out.emplace_back(n);  // i is on the ']'
        } else {
            name += c;
        }
    }
    flush();
    return out;
}

// Follows the path through the events; the deepest value on it gives the line.
class Finder : public nlohmann::json_sax<Json> {
public:
    Finder(std::vector<Step> target, LineCounter& lines) : target_(std::move(target)), lines_(lines) {}
    int line() const { return line_; }

    bool null() override { return value(false); }
    bool boolean(bool) override { return value(false); }
    bool number_integer(number_integer_t) override { return value(true); }
    bool number_unsigned(number_unsigned_t) override { return value(true); }
    bool number_float(number_float_t, const string_t&) override { return value(true); }
    bool string(string_t&) override { return value(false); }
    bool binary(binary_t&) override { return value(false); }
    bool start_object(std::size_t) override {
        if (!value(false)) return false;
        frames_.push_back({true, {}, 0, 0});
        return true;
    }
    bool key(string_t& k) override {
        frames_.back().key = k;
        return true;
    }
    bool end_object() override { return close(); }
    bool start_array(std::size_t) override {
        if (!value(false)) return false;
        frames_.push_back({false, {}, 0, 0});
        return true;
    }
    bool end_array() override { return close(); }
    bool parse_error(std::size_t, const std::string&, const nlohmann::json::exception&) override { return false; }

private:
    struct Frame {
        bool object;
        std::string key;        // of the member being read
        std::size_t count = 0;  // values of the array so far
        std::size_t index = 0;  // of the one being read
    };

    // Called as a value starts; false (stop) once the target itself is found.
    bool value(bool number) {
        if (!frames_.empty() && !frames_.back().object) frames_.back().index = frames_.back().count++;
        const std::size_t depth = frames_.size();
        bool on_path = depth <= target_.size();
        for (std::size_t i = 0; on_path && i < depth; ++i) {
            const Frame& f = frames_[i];
            const Step& s = target_[i];
            on_path = f.object ? (std::holds_alternative<std::string>(s) && std::get<std::string>(s) == f.key)
                               : (std::holds_alternative<std::size_t>(s) && std::get<std::size_t>(s) == f.index);
        }
        if (on_path && static_cast<int>(depth) > depth_) {
            depth_ = static_cast<int>(depth);
            line_ = lines_.line(number);
        }
        return !(on_path && depth == target_.size());
    }
    bool close() {
        frames_.pop_back();
        return true;
    }

    std::vector<Step> target_;
    LineCounter& lines_;
    std::vector<Frame> frames_;
    int depth_ = -1;
    int line_ = 1;
};

void number_text(std::string& out, double x) {
    if (!std::isfinite(x)) {
        out += "null";  // JSON has no NaN or infinity; a reader sees a missing value
        return;
    }
    char buf[64];
    std::to_chars_result r;
    if (x == std::floor(x) && std::abs(x) < 1e15)
        r = std::to_chars(buf, buf + sizeof buf, static_cast<long long>(x));
    else
        r = std::to_chars(buf, buf + sizeof buf, x);  // shortest text that reads back to x
    out.append(buf, r.ptr);
}

template <class T>
void integer_text(std::string& out, T x) {
    char buf[32];
    const std::to_chars_result r = std::to_chars(buf, buf + sizeof buf, x);
    out.append(buf, r.ptr);
}

void string_text(std::string& out, const std::string& s) {
    // nlohmann's escaping; bytes that are not UTF-8 (a path in another encoding) become U+FFFD
    // rather than a file the reader rejects.
    out += Json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void newline(std::string& out, int depth) {
    out += '\n';
    out.append(static_cast<std::size_t>(2 * depth), ' ');
}

void dump_to(std::string& out, const Json& v, int depth) {
    using T = Json::value_t;
    switch (v.type()) {
        case T::boolean: out += v.get<bool>() ? "true" : "false"; break;
        case T::number_integer: integer_text(out, v.get<std::int64_t>()); break;
        case T::number_unsigned: integer_text(out, v.get<std::uint64_t>()); break;
        case T::number_float: number_text(out, v.get<double>()); break;
        case T::string: string_text(out, v.get_ref<const std::string&>()); break;
        case T::array: {
            const bool flat = std::none_of(v.begin(), v.end(), [](const Json& e) { return e.is_structured(); });
            out += '[';
            bool first = true;
            for (const Json& e : v) {
                if (!first) out += flat ? ", " : ",";
                first = false;
                if (!flat) newline(out, depth + 1);
                dump_to(out, e, depth + 1);
            }
            if (!flat && !v.empty()) newline(out, depth);
            out += ']';
            break;
        }
        case T::object: {
            out += '{';
            bool first = true;
            for (const auto& [key, e] : v.items()) {
                if (!first) out += ',';
                first = false;
                newline(out, depth + 1);
                string_text(out, key);
                out += ": ";
                dump_to(out, e, depth + 1);
            }
            if (!v.empty()) newline(out, depth);
            out += '}';
            break;
        }
        default: out += "null"; break;  // null; binary and discarded never come from text
    }
}

}  // namespace

Json parse_json(const std::string& text, const std::string& source_name) {
    if (std::all_of(text.begin(), text.end(), [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }))
        throw ParseError(source_name, 1, "the file is empty (expected a JSON value)");
    LineCounter lines(text);
    Builder builder(text, source_name, lines);
    Json::sax_parse(lines.begin(), lines.end(text), &builder);
    return builder.take();
}

int json_line(const std::string& text, const std::string& field) {
    LineCounter lines(text);
    Finder finder(steps_of(field), lines);
    Json::sax_parse(lines.begin(), lines.end(text), &finder);  // stops at the target or an error
    return finder.line();
}

std::string dump_json(const Json& json) {
    std::string out;
    dump_to(out, json, 0);
    out += '\n';
    return out;
}

}  // namespace monaca::detail
