// Dictionaries and tokens as text, written as OpenFOAM writes them (numbers in its default
// precision, keywords quoted where needed, nested dictionaries indented).
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/dictionary/DictionaryData.hpp"

namespace pcisph {

bool isIntegerText(const std::string& s)
{
    std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
    if (i >= s.size()) return false;
    for (; i < s.size(); ++i)
        if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
}

namespace {

std::string formatNumber(const std::string& s)
{
    if (isIntegerText(s)) {
        errno = 0;
        const long long v = std::strtoll(s.c_str(), nullptr, 10);
        if (errno == 0 && v >= INT_MIN && v <= INT_MAX) return std::to_string(v); // an OpenFOAM label
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", std::strtod(s.c_str(), nullptr)); // OpenFOAM's precision 6
    return buf;
}

std::string quote(const std::string& s)
{
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string keywordText(const DictionaryEntry& e) { return e.quoted ? quote(e.keyword) : e.keyword; }

void writeDict(std::ostringstream& os, const DictImpl& d, int indent)
{
    const std::string ind(indent, ' ');
    for (const auto& e : d.entries) {
        const std::string key = keywordText(e);
        if (e.isDict) {
            os << ind << key << '\n' << ind << "{\n";
            writeDict(os, DictionaryParser::impl(*e.dict), indent + 4);
            os << ind << "}\n";
        } else if (e.tokens.empty()) {
            os << ind << key << ";\n";
        } else {
            os << ind << key << std::string(key.size() < 15 ? 16 - key.size() : 1, ' ') << tokensToText(e.tokens)
               << ";\n";
        }
    }
}

} // namespace

std::string tokenToText(const Token& t)
{
    switch (t.kind) {
    case TokenKind::Number: return formatNumber(t.text);
    case TokenKind::String: return quote(t.text);
    case TokenKind::Verbatim: return "#{" + t.text + "#}";
    default: return t.text;
    }
}

std::string tokensToText(const std::vector<Token>& tokens)
{
    std::string s;
    for (const auto& t : tokens) {
        if (!s.empty()) s += ' ';
        s += tokenToText(t);
    }
    return s;
}

std::string dictContentsText(const DictImpl& impl)
{
    std::string s;
    for (const auto& e : impl.entries) {
        if (!s.empty()) s += ' ';
        s += keywordText(e);
        if (e.isDict) {
            const std::string inner = dictContentsText(DictionaryParser::impl(*e.dict));
            s += inner.empty() ? " { }" : " { " + inner + " }";
        } else {
            if (!e.tokens.empty()) s += ' ' + tokensToText(e.tokens);
            s += ';';
        }
    }
    return s;
}

std::string Dictionary::toString() const
{
    std::ostringstream os;
    writeDict(os, *impl_, 0);
    return os.str();
}

} // namespace pcisph
