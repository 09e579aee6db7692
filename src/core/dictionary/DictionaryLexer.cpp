// DictionaryLexer: OpenFOAM's tokens (words, strings, numbers, punctuation, $variables,
// #directives, #{ verbatim #}), comments dropped, each with its line and byte offsets.
#include "core/dictionary/DictionaryLexer.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>

namespace pcisph::dictionaryReading {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

namespace {

// Characters that stand alone as punctuation tokens when they begin a token.
bool isPunctChar(char c)
{
    return c == ';' || c == '(' || c == ')' || c == '[' || c == ']' || c == '{' || c == '}' || c == ':' || c == ',' ||
           c == '=' || c == '*' || c == '/';
}

// A character that may continue a word (OpenFOAM's word::valid; '[' and ']' end a word here so
// that dimension sets such as [m^2 s^-1] split cleanly).
bool isWordChar(char c)
{
    return !isSpace(c) && c != '"' && c != '/' && c != ';' && c != '{' && c != '}' && c != '[' && c != ']';
}

bool isNumberChar(char c)
{
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-';
}

bool fullyNumeric(const std::string& s)
{
    if (s.empty()) return false;
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    if (end != s.c_str() + s.size()) return false;
    // strtod accepts "inf", "nan" and hex; OpenFOAM numbers are decimal only.
    return std::any_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }) &&
           std::all_of(s.begin(), s.end(), isNumberChar);
}

} // namespace

bool Lexer::next(Token& out)
{

    const std::string& s = s_;
    const std::string& fileName = fileName_;
    const std::size_t n = s.size();
    std::size_t& i = i_;
    int& line = line_;
    bool got = false;
    auto push = [&](TokenKind k, std::string text, std::size_t b, std::size_t e, int ln) {
        out.kind = k;
        out.text = std::move(text);
        out.line = ln;
        out.begin = b;
        out.end = e;
        got = true;
    };
    while (i < n && !got) {
        const char c = s[i];
        if (c == '\n') {
            ++line;
            ++i;
            continue;
        }
        if (isSpace(c)) {
            ++i;
            continue;
        }
        if (c == '/' && i + 1 < n && s[i + 1] == '/') {
            while (i < n && s[i] != '\n') ++i;
            continue;
        }
        if (c == '/' && i + 1 < n && s[i + 1] == '*') {
            const int start = line;
            std::size_t j = i + 2;
            while (j + 1 < n && !(s[j] == '*' && s[j + 1] == '/')) {
                if (s[j] == '\n') ++line;
                ++j;
            }
            if (j + 1 >= n) throw InputError(fileName, start, "unterminated comment '/*'", "missing '*/'");
            i = j + 2;
            continue;
        }
        if (c == '"') {
            const int start = line;
            std::string text;
            std::size_t j = i + 1;
            while (j < n && s[j] != '"') {
                if (s[j] == '\\' && j + 1 < n && (s[j + 1] == '"' || s[j + 1] == '\\')) {
                    if (s[j + 1] == '"') {
                        text += '"';
                        j += 2;
                        continue;
                    }
                }
                if (s[j] == '\n') ++line;
                text += s[j++];
            }
            if (j >= n) throw InputError(fileName, start, "unterminated string", "missing closing '\"'");
            push(TokenKind::String, std::move(text), i, j + 1, start);
            i = j + 1;
            continue;
        }
        if (c == '#' && i + 1 < n && s[i + 1] == '{') {
            const int start = line;
            std::size_t j = i + 2;
            while (j + 1 < n && !(s[j] == '#' && s[j + 1] == '}')) {
                if (s[j] == '\n') ++line;
                ++j;
            }
            if (j + 1 >= n) throw InputError(fileName, start, "unterminated verbatim block '#{'", "missing '#}'");
            push(TokenKind::Verbatim, s.substr(i + 2, j - i - 2), i, j + 2, start);
            i = j + 2;
            continue;
        }
        if (c == '#') {
            std::size_t j = i + 1;
            while (j < n && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
            if (j == i + 1) throw InputError(fileName, line, "stray '#'", "expected a directive such as #include");
            push(TokenKind::Directive, s.substr(i, j - i), i, j, line);
            i = j;
            continue;
        }
        if (c == '$') {
            std::size_t j = i + 1;
            if (j < n && s[j] == '{') {
                int depth = 0;
                while (j < n) {
                    if (s[j] == '{') ++depth;
                    if (s[j] == '}' && --depth == 0) break;
                    if (s[j] == '\n') break;
                    ++j;
                }
                if (j >= n || s[j] != '}')
                    throw InputError(fileName, line, "unterminated variable '${'", "missing '}'");
                ++j;
            } else {
                int depth = 0;
                while (j < n && (isWordChar(s[j]) || s[j] == '/')) {
                    if (s[j] == '/' && j + 1 < n && (s[j + 1] == '/' || s[j + 1] == '*')) break;
                    if (s[j] == '(') ++depth;
                    else if (s[j] == ')') {
                        if (depth == 0) break;
                        --depth;
                    }
                    ++j;
                }
            }
            push(TokenKind::Variable, s.substr(i, j - i), i, j, line);
            i = j;
            continue;
        }
        if (isPunctChar(c)) {
            push(TokenKind::Punct, std::string(1, c), i, i + 1, line);
            ++i;
            continue;
        }
        const bool numberStart = std::isdigit(static_cast<unsigned char>(c)) ||
                                 ((c == '-' || c == '+' || c == '.') && i + 1 < n &&
                                  (std::isdigit(static_cast<unsigned char>(s[i + 1])) || s[i + 1] == '.'));
        if (numberStart) {
            std::size_t j = i + 1;
            while (j < n && isNumberChar(s[j])) ++j;
            const bool ends = j >= n || !isWordChar(s[j]) || s[j] == '(' || s[j] == ')' || s[j] == ',' || s[j] == ':';
            std::string text = s.substr(i, j - i);
            if (ends && fullyNumeric(text)) {
                push(TokenKind::Number, std::move(text), i, j, line);
                i = j;
                continue;
            }
        }
        if ((c == '-' || c == '+') && (i + 1 >= n || !isWordChar(s[i + 1]))) {
            push(TokenKind::Punct, std::string(1, c), i, i + 1, line);
            ++i;
            continue;
        }
        // A word; parentheses inside it must balance: div(phi,U)
        std::size_t j = i;
        int depth = 0;
        while (j < n && isWordChar(s[j])) {
            if (s[j] == '(') ++depth;
            else if (s[j] == ')') {
                if (depth == 0) break;
                --depth;
            }
            ++j;
        }
        push(TokenKind::Word, s.substr(i, j - i), i, j, line);
        i = j;
    }
    return got;
}

} // namespace pcisph::dictionaryReading

namespace pcisph {

std::vector<Token> DictionaryParser::lex(const std::string& s, const std::string& fileName)
{
    std::vector<Token> toks;
    dictionaryReading::Lexer lexer(s, fileName);
    Token t;
    while (lexer.next(t)) toks.push_back(std::move(t));
    return toks;
}

} // namespace pcisph
