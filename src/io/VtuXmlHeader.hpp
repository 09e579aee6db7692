// The XML header of a VTU file (everything before <AppendedData>), parsed by a small strict
// parser: no DTDs, no entities beyond the five predefined ones, a bounded depth; any flaw is
// an InputError naming the file and the byte.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "io/FileMessages.hpp"

namespace pcisph::io {

namespace fs = std::filesystem;

/// An element of the XML header: its name, attributes, character data (DataArray only) and
/// children.
struct XmlElement
{
    std::string name;
    std::vector<std::pair<std::string, std::string>> attributes;
    std::string text;
    std::vector<XmlElement> children;
    std::size_t position = 0; // byte offset of '<' in the file

    const std::string* attribute(const char* key) const
    {
        for (const auto& [k, v] : attributes)
            if (k == key) return &v;
        return nullptr;
    }
    std::vector<const XmlElement*> childrenNamed(const char* n) const
    {
        std::vector<const XmlElement*> out;
        for (const auto& c : children)
            if (c.name == n) out.push_back(&c);
        return out;
    }
};

/// The strict XML parser of the header. Stops at the start tag <AppendedData ...> (a child of
/// the root), whose attributes and the offset after its '>' it records.
class XmlHeaderParser
{
public:
    XmlHeaderParser(const fs::path& file, std::string_view bytes) : file_(file), s_(bytes) {}

    XmlElement root;
    const XmlElement* appended = nullptr; // the AppendedData element, if any
    std::size_t appendedStart = 0;        // offset after its '>'

    void parse()
    {
        if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
        // Prolog: the XML declaration, processing instructions, comments.
        for (;;) {
            skipSpace();
            if (startsWith("<?")) skipPast("?>", "an unterminated processing instruction");
            else if (startsWith("<!--")) skipPast("-->", "an unterminated comment");
            else if (startsWith("<!")) error("DOCTYPE and other declarations are not supported in particle files");
            else break;
        }
        if (pos_ >= s_.size() || s_[pos_] != '<') error("expected the <VTKFile> element");

        std::vector<XmlElement*> open;
        if (!startTag(root)) open.push_back(&root);
        while (!open.empty()) {
            XmlElement& top = *open.back();
            if (pos_ >= s_.size()) error("unexpected end of the XML header (unclosed <" + top.name + ">)");
            const char c = s_[pos_];
            if (c != '<') {
                const std::size_t end = s_.find('<', pos_);
                const std::size_t stop = end == std::string::npos ? s_.size() : end;
                // Text is kept for DataArray only (InformationKey values are not used).
                if (top.name == "DataArray") {
                    const std::string_view segment = s_.substr(pos_, stop - pos_);
                    if (segment.find('&') != std::string_view::npos)
                        error("an entity reference in the data of a DataArray");
                    if (!top.text.empty()) top.text += ' '; // text on both sides of a child
                    top.text.append(segment);
                }
                pos_ = stop;
                continue;
            }
            if (startsWith("<!--")) {
                skipPast("-->", "an unterminated comment");
                continue;
            }
            if (startsWith("<?")) {
                skipPast("?>", "an unterminated processing instruction");
                continue;
            }
            if (startsWith("<!")) error("CDATA sections and declarations are not supported in particle files");
            if (startsWith("</")) {
                pos_ += 2;
                const std::string name = xmlName();
                skipSpace();
                expect('>', "'>' closing </" + name);
                if (name != top.name) error("</" + name + "> closes <" + top.name + ">");
                open.pop_back();
                continue;
            }
            if (open.size() >= 16) error("XML elements nested too deeply");
            top.children.emplace_back();
            XmlElement& child = top.children.back();
            const bool empty = startTag(child);
            if (child.name == "AppendedData") {
                if (open.size() != 1) error("<AppendedData> must be a child of <VTKFile>");
                if (empty) error("<AppendedData/> without data");
                appended = &child;
                appendedStart = pos_;
                return;
            }
            if (!empty) open.push_back(&child);
        }
        // After the root: only white space, comments and processing instructions.
        for (;;) {
            skipSpace();
            if (pos_ >= s_.size()) break;
            if (startsWith("<!--")) skipPast("-->", "an unterminated comment");
            else if (startsWith("<?")) skipPast("?>", "an unterminated processing instruction");
            else error("unexpected content after </" + root.name + ">");
        }
    }

private:
    [[noreturn]] void error(const std::string& what) const
    {
        fileError(file_, "malformed XML in the particle file at byte " + std::to_string(pos_) + ": " + what);
    }
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    static bool isNameChar(char c)
    {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.';
    }
    void skipSpace()
    {
        while (pos_ < s_.size() && isSpace(s_[pos_])) ++pos_;
    }
    bool startsWith(const char* t) const { return s_.compare(pos_, std::strlen(t), t) == 0; }
    void skipPast(const char* t, const char* what)
    {
        const std::size_t at = s_.find(t, pos_);
        if (at == std::string::npos) error(what);
        pos_ = at + std::strlen(t);
    }
    void expect(char c, const std::string& what)
    {
        if (pos_ >= s_.size() || s_[pos_] != c) error("expected " + what);
        ++pos_;
    }
    std::string xmlName()
    {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && isNameChar(s_[pos_])) ++pos_;
        if (pos_ == start || pos_ - start > 64) error("expected an XML name");
        return std::string(s_.substr(start, pos_ - start));
    }
    /// Parses <name attr="value" ...> or <name .../> at pos_; true for the empty form.
    bool startTag(XmlElement& e)
    {
        e.position = pos_;
        expect('<', "'<'");
        e.name = xmlName();
        for (;;) {
            const std::size_t before = pos_;
            skipSpace();
            if (pos_ >= s_.size()) error("unterminated <" + e.name + "> tag");
            if (s_[pos_] == '>') {
                ++pos_;
                return false;
            }
            if (startsWith("/>")) {
                pos_ += 2;
                return true;
            }
            if (pos_ == before) error("expected white space between the attributes of <" + e.name + ">");
            std::string key = xmlName();
            skipSpace();
            expect('=', "'=' after the attribute " + key);
            skipSpace();
            if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) error("expected a quoted value of " + key);
            const char quote = s_[pos_++];
            const std::size_t end = s_.find(quote, pos_);
            if (end == std::string::npos) error("unterminated value of " + key);
            std::string value = unescape(std::string(s_.substr(pos_, end - pos_)));
            pos_ = end + 1;
            if (e.attribute(key.c_str())) error("attribute " + key + " given twice in <" + e.name + ">");
            if (e.attributes.size() >= 64) error("too many attributes in <" + e.name + ">");
            e.attributes.emplace_back(std::move(key), std::move(value));
        }
    }
    std::string unescape(const std::string& v) const
    {
        if (v.find('<') != std::string::npos) error("'<' in an attribute value");
        if (v.find('&') == std::string::npos) return v;
        std::string out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (v[i] != '&') {
                out += v[i];
                continue;
            }
            static const std::pair<const char*, char> entities[] = {
                {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
            bool known = false;
            for (const auto& [name, c] : entities)
                if (v.compare(i, std::strlen(name), name) == 0) {
                    out += c;
                    i += std::strlen(name) - 1;
                    known = true;
                    break;
                }
            if (!known) error("an unsupported entity reference in an attribute value");
        }
        return out;
    }

    const fs::path& file_;
    std::string_view s_;
    std::size_t pos_ = 0;
};

/// A non-negative integer attribute (counts, offsets); `limit` bounds it.
inline std::uint64_t countAttribute(const fs::path& file, const XmlElement& e, const char* key,
                                    const std::string& where, std::uint64_t limit,
                                    const std::uint64_t* fallback = nullptr)
{
    const std::string* v = e.attribute(key);
    if (!v) {
        if (fallback) return *fallback;
        fileError(file, where + " has no " + key + " (expected a count)");
    }
    std::uint64_t n = 0;
    bool ok = !v->empty() && v->size() <= 20;
    for (char c : *v) {
        if (c < '0' || c > '9') {
            ok = false;
            break;
        }
        n = n * 10 + std::uint64_t(c - '0');
    }
    if (!ok || n > limit)
        fileError(file, where + " has " + key + "=\"" + shown(*v) + "\", expected a whole number up to " +
                            std::to_string(limit));
    return n;
}

} // namespace pcisph::io
