// particles.vtu.series: the JSON file ParaView reads as a time series, written by us and
// read back (ours or ParaView's) with errors that name the file and line.
#include "io/ParticleFile.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "core/AtomicFile.hpp"
#include "io/FileMessages.hpp"

namespace fs = std::filesystem;

namespace pcisph {

using io::shortestDecimal;
using io::shown;

namespace {

std::string jsonQuote(const std::string& s)
{
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out + "\"";
}

/// A small JSON reader: enough for the series files ParaView and we write, with errors that
/// name the file and line.
class JsonReader
{
public:
    JsonReader(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {}

    struct Value
    {
        enum Kind { null, boolean, number, string, array, object } kind = null;
        double num = 0;
        std::string str;
        std::vector<Value> items;                           // array
        std::vector<std::pair<std::string, Value>> members; // object
        int line = 0;

        const Value* member(const std::string& key) const
        {
            for (const auto& m : members)
                if (m.first == key) return &m.second;
            return nullptr;
        }
    };

    Value document()
    {
        Value v = value();
        skipSpace();
        if (pos_ != text_.size()) error("unexpected text after the JSON document");
        return v;
    }

    [[noreturn]] void error(const std::string& what, int line = 0) const
    {
        throw InputError(file_, line ? line : line_, what);
    }

private:
    void skipSpace()
    {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
    }
    char peek()
    {
        skipSpace();
        if (pos_ >= text_.size()) error("unexpected end of the JSON document");
        return text_[pos_];
    }
    void expect(char c)
    {
        if (peek() != c)
            error(std::string("expected '") + c + "' but found '" + shown(std::string_view(&text_[pos_], 1)) + "'");
        ++pos_;
    }

    /// A series file nests three levels; 64 keeps a hostile file off the end of the stack.
    static constexpr int maxDepth = 64;

    Value value(int depth = 0)
    {
        if (depth > maxDepth) error("JSON nested more than " + std::to_string(maxDepth) + " levels deep");
        Value v;
        const char c = peek();
        v.line = line_;
        if (c == '{') {
            v.kind = Value::object;
            ++pos_;
            if (peek() == '}') {
                ++pos_;
                return v;
            }
            for (;;) {
                if (peek() != '"') error("expected a quoted key in a JSON object");
                std::string key = stringLiteral();
                expect(':');
                v.members.emplace_back(std::move(key), value(depth + 1));
                if (peek() == ',') {
                    ++pos_;
                    continue;
                }
                expect('}');
                return v;
            }
        }
        if (c == '[') {
            v.kind = Value::array;
            ++pos_;
            if (peek() == ']') {
                ++pos_;
                return v;
            }
            for (;;) {
                v.items.push_back(value(depth + 1));
                if (peek() == ',') {
                    ++pos_;
                    continue;
                }
                expect(']');
                return v;
            }
        }
        if (c == '"') {
            v.kind = Value::string;
            v.str = stringLiteral();
            return v;
        }
        for (const char* word : {"true", "false", "null"}) {
            if (text_.compare(pos_, std::strlen(word), word) == 0) {
                pos_ += std::strlen(word);
                v.kind = word[0] == 'n' ? Value::null : Value::boolean;
                v.num = word[0] == 't';
                return v;
            }
        }
        const char* begin = text_.c_str() + pos_;
        char* end = nullptr;
        errno = 0;
        v.num = std::strtod(begin, &end);
        if (end == begin || errno == ERANGE) error("expected a JSON value");
        v.kind = Value::number;
        pos_ += std::size_t(end - begin);
        return v;
    }

    std::string stringLiteral()
    {
        expect('"');
        std::string s;
        while (pos_ < text_.size() && text_[pos_] != '"') {
            char c = text_[pos_++];
            if (c == '\n') error("unterminated JSON string");
            if (c == '\\') {
                if (pos_ >= text_.size()) break;
                char e = text_[pos_++];
                switch (e) {
                case 'n': s += '\n'; break;
                case 't': s += '\t'; break;
                case 'r': s += '\r'; break;
                case 'b': s += '\b'; break;
                case 'f': s += '\f'; break;
                case 'u': {
                    if (pos_ + 4 > text_.size()) error("bad \\u escape in a JSON string");
                    unsigned code = 0;
                    for (int k = 0; k < 4; ++k) {
                        const char h = text_[pos_ + std::size_t(k)];
                        const int d = h >= '0' && h <= '9'   ? h - '0'
                                      : h >= 'a' && h <= 'f' ? h - 'a' + 10
                                      : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                             : -1;
                        if (d < 0) error("bad \\u escape in a JSON string (expected four hex digits)");
                        code = code * 16 + unsigned(d);
                    }
                    pos_ += 4;
                    // UTF-8 of a BMP code point (file names are ASCII in practice).
                    if (code < 0x80) s += char(code);
                    else if (code < 0x800) {
                        s += char(0xC0 | (code >> 6));
                        s += char(0x80 | (code & 0x3F));
                    } else {
                        s += char(0xE0 | (code >> 12));
                        s += char(0x80 | ((code >> 6) & 0x3F));
                        s += char(0x80 | (code & 0x3F));
                    }
                    break;
                }
                default: s += e;
                }
            } else {
                s += c;
            }
        }
        if (pos_ >= text_.size()) error("unterminated JSON string");
        ++pos_;
        return s;
    }

    std::string text_, file_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

bool sameTime(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b)); }

} // namespace

ParticleSeries ParticleSeries::read(const fs::path& caseDir)
{
    const fs::path file = caseDir / "particles.vtu.series";
    ParticleSeries series;
    std::error_code ec;
    if (!fs::exists(file, ec)) return series;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string(), 0, "cannot open the series file");
    std::ostringstream text;
    text << in.rdbuf();

    JsonReader json(text.str(), file.string());
    const auto doc = json.document();
    if (doc.kind != JsonReader::Value::object)
        json.error("expected a JSON object {\"file-series-version\": ..., \"files\": [...]}", doc.line);
    const auto* files = doc.member("files");
    if (!files || files->kind != JsonReader::Value::array)
        json.error("expected a \"files\" list of {\"name\": ..., \"time\": ...}", doc.line);
    for (const auto& f : files->items) {
        const auto* name = f.kind == JsonReader::Value::object ? f.member("name") : nullptr;
        const auto* time = f.kind == JsonReader::Value::object ? f.member("time") : nullptr;
        if (!name || name->kind != JsonReader::Value::string || !time || time->kind != JsonReader::Value::number)
            json.error("expected {\"name\": \"<time>/particles.vtu\", \"time\": <number>}", f.line);
        series.entries_.push_back({name->str, time->num});
    }
    std::stable_sort(series.entries_.begin(), series.entries_.end(),
                     [](const Entry& a, const Entry& b) { return a.time < b.time; });
    return series;
}

void ParticleSeries::add(const std::string& timeName, double time, const std::string& fileName)
{
    const std::string name = timeName + "/" + fileName;
    const std::string folder = timeName + "/";
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) {
                                      return e.name.compare(0, folder.size(), folder) == 0 || sameTime(e.time, time);
                                  }),
                   entries_.end());
    auto at = std::upper_bound(entries_.begin(), entries_.end(), time,
                               [](double t, const Entry& e) { return t < e.time; });
    entries_.insert(at, Entry{name, time});
}

void ParticleSeries::dropAfter(double time)
{
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.time > time && !sameTime(e.time, time); }),
                   entries_.end());
}

void ParticleSeries::remove(const std::string& timeName)
{
    const std::string folder = timeName + "/";
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.name.compare(0, folder.size(), folder) == 0; }),
                   entries_.end());
}

void ParticleSeries::write(const fs::path& caseDir) const
{
    const fs::path file = caseDir / "particles.vtu.series";
    std::string text = "{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [";
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        text += i ? ",\n" : "\n";
        text += "    { \"name\" : " + jsonQuote(entries_[i].name) +
                ", \"time\" : " + shortestDecimal(entries_[i].time) + " }";
    }
    text += entries_.empty() ? "]\n}\n" : "\n  ]\n}\n";

    writeTextAtomically(file, text);
}

} // namespace pcisph
