// DictionaryEditor: edits one entry of a dictionary file by its source offsets, so comments and
// layout elsewhere stay byte for byte; every edit is re-read before it is accepted.
#include "core/dictionary/DictionaryEditor.hpp"

#include <fstream>
#include <sstream>
#include <system_error>

#include "core/AtomicFile.hpp"
#include "core/dictionary/DictionaryData.hpp"
#include "core/error/RunErrors.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }

std::string trim(const std::string& s)
{
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}

std::string keywordForFile(const std::string& k)
{
    if (!k.empty() && k.find_first_of(" \t\n\"/;{}()[]$#") == std::string::npos) return k;
    std::string q = "\"";
    for (char c : k) q += c == '"' ? std::string("\\\"") : std::string(1, c);
    return q + "\"";
}

std::string padded(const std::string& key) { return key + std::string(key.size() < 15 ? 16 - key.size() : 1, ' '); }

struct Located
{
    const DictImpl* parent = nullptr;
    const DictionaryEntry* entry = nullptr;
    std::size_t depth = 0; // parts[depth] is the first keyword not found (or the entry's)
};

Located locate(const DictImpl& top, const std::vector<std::string>& parts, const std::string& fileName,
               const std::string& scoped)
{
    Located loc;
    const DictImpl* d = &top;
    for (std::size_t i = 0; i < parts.size(); ++i) {
        const DictionaryEntry* e = d->findExact(parts[i]);
        loc.parent = d;
        loc.depth = i;
        if (!e) return loc;
        if (i + 1 == parts.size()) {
            loc.entry = e;
            return loc;
        }
        if (!e->isDict)
            throw InputError(fileName, e->line, "'" + parts[i] + "' in '" + scoped + "' is not a dictionary");
        d = &DictionaryParser::impl(*e->dict);
    }
    return loc;
}

// The entry text for keywords parts[from..] holding value, one level of indentation per dictionary.
std::string block(const std::vector<std::string>& parts, std::size_t from, const std::string& value,
                  const std::string& indent)
{
    const std::string key = keywordForFile(parts[from]);
    if (from + 1 == parts.size()) {
        if (!value.empty() && value[0] == '{') return indent + key + "\n" + indent + value + "\n";
        return indent + padded(key) + value + ";\n";
    }
    return indent + key + "\n" + indent + "{\n" + block(parts, from + 1, value, indent + "    ") + indent + "}\n";
}

std::size_t lineStart(const std::string& t, std::size_t pos)
{
    while (pos > 0 && t[pos - 1] != '\n') --pos;
    return pos;
}

std::size_t lineEnd(const std::string& t, std::size_t pos)
{
    while (pos < t.size() && t[pos] != '\n') ++pos;
    return pos;
}

std::vector<std::string> tokenTexts(const std::vector<Token>& toks)
{
    std::vector<std::string> v;
    for (const auto& t : toks) v.push_back(std::to_string(static_cast<int>(t.kind)) + t.text);
    return v;
}

Dictionary parseRaw(const std::string& text, const std::string& fileName, const fs::path& path,
                    DictionaryReadOptions opts)
{
    opts.expand = false;
    return DictionaryParser::parse(text, fileName, path, opts);
}

} // namespace

std::vector<std::string> splitScopedName(const std::string& s)
{
    std::vector<std::string> parts;
    const char sep = s.find('/') != std::string::npos ? '/' : '.';
    std::string cur;
    for (char c : s) {
        if (c == sep) {
            if (!cur.empty()) parts.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    if (!cur.empty()) parts.push_back(cur);
    if (parts.empty()) throw InputError("empty entry name '" + s + "'");
    return parts;
}

DictionaryEditor DictionaryEditor::read(const fs::path& file, const DictionaryReadOptions& opts)
{
    std::ifstream in(file, std::ios::binary);
    const std::string shown = displayName(file.string());
    if (!in || fs::is_directory(file))
        throw InputError(shown, 0, "cannot open dictionary file (no such file or not readable)");
    std::ostringstream ss;
    ss << in.rdbuf();
    DictionaryEditor ed(ss.str(), shown, file, opts);
    parseRaw(ed.text_, ed.fileName_, ed.path_, ed.opts_); // a malformed file is refused up front
    return ed;
}

DictionaryEditor::DictionaryEditor(std::string text, std::string fileName, fs::path path, DictionaryReadOptions opts)
    : text_(std::move(text)), fileName_(std::move(fileName)), path_(std::move(path)), opts_(std::move(opts))
{
}

bool DictionaryEditor::holds(const std::string& scoped) const
{
    const Dictionary raw = parseRaw(text_, fileName_, path_, opts_);
    return locate(DictionaryParser::impl(raw), splitScopedName(scoped), fileName_, scoped).entry != nullptr;
}

void DictionaryEditor::check(const std::string& newText, const std::string& what) const
{
    // The edited text must read as the old one did: as written, and expanded if the old one was.
    try {
        parseRaw(newText, fileName_, path_, opts_);
    } catch (const InputError& e) {
        throw InputError(fileName_, 0, what + " would leave a dictionary that does not read", e.what());
    }
    bool oldExpands = true;
    DictionaryReadOptions expanded = opts_;
    expanded.expand = true;
    try {
        DictionaryParser::parse(text_, fileName_, path_, expanded);
    } catch (const InputError&) {
        oldExpands = false;
    }
    if (oldExpands) {
        try {
            DictionaryParser::parse(newText, fileName_, path_, expanded);
        } catch (const InputError& e) {
            throw InputError(fileName_, 0, what + " would leave a dictionary that does not read", e.what());
        }
    }
}

void DictionaryEditor::set(const std::string& scoped, const std::string& valueIn)
{
    const std::string value = trim(valueIn);
    const std::vector<std::string> parts = splitScopedName(scoped);
    const std::string what = "setting '" + scoped + "' to '" + value + "'";
    // The value must be one value: balanced, without a ';' of its own outside braces.
    std::vector<Token> valueTokens;
    try {
        valueTokens = DictionaryParser::lex(value, "<value of " + scoped + ">");
    } catch (const InputError& e) {
        throw InputError(fileName_, 0, what + ": bad value", e.what());
    }
    const bool isDictValue = !valueTokens.empty() && valueTokens.front().isPunct('{');

    const Dictionary raw = parseRaw(text_, fileName_, path_, opts_);
    const Located loc = locate(DictionaryParser::impl(raw), parts, fileName_, scoped);
    std::string t = text_;
    if (loc.entry) {
        const SourceSpan& sp = loc.entry->span;
        if (!sp.valid) throw InputError(fileName_, loc.entry->line, "cannot edit '" + scoped + "' here");
        if (loc.entry->isDict) {
            t.replace(sp.valueBegin, sp.valueEnd - sp.valueBegin, isDictValue ? value : value + ";");
        } else if (isDictValue) {
            t.replace(sp.valueBegin, sp.end - sp.valueBegin, value);
        } else if (sp.valueBegin == sp.valueEnd) { // "keyword;"
            const bool spaced = sp.valueBegin > 0 && isBlank(t[sp.valueBegin - 1]);
            t.insert(sp.valueBegin, (spaced ? "" : " ") + value);
        } else {
            t.replace(sp.valueBegin, sp.valueEnd - sp.valueBegin, value);
        }
    } else {
        const DictImpl& parent = *loc.parent;
        if (!parent.parent) {
            // Top level: after the last entry of the file (before the closing banner comment).
            std::size_t pos = t.size();
            std::size_t lastEnd = 0;
            for (const auto& e : parent.entries)
                if (e.span.valid) lastEnd = std::max(lastEnd, e.span.end);
            std::string ins = block(parts, loc.depth, value, "");
            if (lastEnd > 0) {
                pos = lineEnd(t, lastEnd);
                if (pos < t.size()) ++pos; // after the newline
                else ins = "\n" + ins;
            } else if (!t.empty() && t.back() != '\n') {
                ins = "\n" + ins;
            }
            t.insert(pos, ins);
        } else {
            if (!parent.openValid) throw InputError(fileName_, parent.line, "cannot add to '" + parent.name + "' here");
            const std::size_t cb = parent.closeBrace;
            const std::size_t ls = lineStart(t, cb);
            bool ownLine = true;
            for (std::size_t k = ls; k < cb; ++k) ownLine = ownLine && isBlank(t[k]);
            if (ownLine) {
                t.insert(ls, block(parts, loc.depth, value, t.substr(ls, cb - ls) + "    "));
            } else { // "a { b 1; }": stay on the line
                std::string one = block(parts, loc.depth, value, "");
                for (auto& c : one)
                    if (c == '\n') c = ' ';
                std::string piece = trim(one);
                std::size_t at = cb;
                while (at > 0 && isBlank(t[at - 1])) --at;
                t.insert(at, " " + piece);
            }
        }
    }
    check(t, what);
    // The entry must now hold exactly the value given (no ';' slipped in to add other entries).
    const Dictionary after = parseRaw(t, fileName_, path_, opts_);
    const Located now = locate(DictionaryParser::impl(after), parts, fileName_, scoped);
    bool ok = now.entry != nullptr;
    if (ok && isDictValue) ok = now.entry->isDict;
    else if (ok) ok = !now.entry->isDict && tokenTexts(now.entry->tokens) == tokenTexts(valueTokens);
    if (!ok) throw InputError(fileName_, 0, what + ": bad value", "give one value, e.g. 0.5, (0 0 1) or { type x; }");
    text_ = std::move(t);
}

void DictionaryEditor::remove(const std::string& scoped)
{
    const std::vector<std::string> parts = splitScopedName(scoped);
    std::string t = text_;
    bool removed = false;
    for (int round = 0; round < 1000; ++round) { // every occurrence of the keyword
        const Dictionary raw = parseRaw(t, fileName_, path_, opts_);
        const Located loc = locate(DictionaryParser::impl(raw), parts, fileName_, scoped);
        if (!loc.entry) break;
        const SourceSpan& sp = loc.entry->span;
        if (!sp.valid) throw InputError(fileName_, loc.entry->line, "cannot remove '" + scoped + "' here");
        std::size_t from = sp.keyBegin, to = sp.end;
        const std::size_t ls = lineStart(t, from), le = lineEnd(t, to);
        bool blankBefore = true;
        for (std::size_t k = ls; k < from; ++k) blankBefore = blankBefore && isBlank(t[k]);
        std::size_t k = to;
        while (k < le && isBlank(t[k])) ++k;
        const bool blankAfter = k == le || t.compare(k, 2, "//") == 0;
        if (blankBefore && blankAfter) { // the entry had its own line(s): remove them whole
            from = ls;
            to = le < t.size() ? le + 1 : le;
        }
        t.erase(from, to - from);
        removed = true;
    }
    if (!removed) throw InputError(fileName_, 0, "no entry '" + scoped + "' to remove");
    check(t, "removing '" + scoped + "'");
    text_ = std::move(t);
}

void DictionaryEditor::write(const fs::path& file) const { writeFileAtomically(file, text_); }

void writeFileAtomically(const fs::path& file, const std::string& text)
{
    AtomicFile atomic(file, AtomicFile::Folder::mustExist);
    {
        std::ofstream out(atomic.temporary(), std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) throw InputError(file.string(), 0, "cannot write the dictionary file");
    }
    std::error_code ec;
    const auto perms = fs::status(file, ec).permissions();
    if (!ec) fs::permissions(atomic.temporary(), perms, ec);
    try {
        atomic.commit();
    } catch (const WriteError& e) {
        throw InputError(file.string(), 0,
                         "cannot replace the dictionary file: " +
                             std::error_code(e.errorNumber(), std::generic_category()).message());
    }
}

namespace {
std::string indentLines(const std::string& s, const std::string& indent)
{
    std::string out;
    std::size_t i = 0;
    while (i < s.size()) {
        const std::size_t e = s.find('\n', i);
        const std::string line = s.substr(i, e == std::string::npos ? std::string::npos : e - i);
        out += (line.empty() ? "" : indent) + line + "\n";
        if (e == std::string::npos) break;
        i = e + 1;
    }
    return out;
}
} // namespace

std::string entryToText(const Dictionary& dict, const std::string& scoped, bool valueOnly)
{
    const DictImpl& top = DictionaryParser::impl(dict);
    const DictionaryEntry* e = top.findScoped(scoped, false);
    if (!e) throw InputError(dict.fileName(), 0, "no entry '" + scoped + "'");
    const std::string key = e->quoted ? "\"" + e->keyword + "\"" : e->keyword;
    if (e->isDict) {
        const std::string body = "{\n" + indentLines(e->dict->toString(), "    ") + "}\n";
        return valueOnly ? body : key + "\n" + body;
    }
    const std::string v = tokensToText(e->tokens);
    if (valueOnly) return v + "\n";
    return (v.empty() ? key : padded(key) + v) + ";\n";
}

std::vector<std::string> entryKeywords(const Dictionary& dict, const std::string& scoped)
{
    const DictImpl* d = &DictionaryParser::impl(dict);
    if (!scoped.empty()) {
        const DictionaryEntry* e = d->findScoped(scoped, false);
        if (!e) throw InputError(dict.fileName(), 0, "no entry '" + scoped + "'");
        if (!e->isDict) throw InputError(*e->file, e->line, "'" + scoped + "' is not a dictionary");
        d = &DictionaryParser::impl(*e->dict);
    }
    std::vector<std::string> k;
    for (const auto& e : d->entries) k.push_back(e.quoted ? "\"" + e.keyword + "\"" : e.keyword);
    return k;
}

} // namespace pcisph
