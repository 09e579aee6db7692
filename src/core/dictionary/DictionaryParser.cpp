// DictionaryParser: lexer and parser of OpenFOAM's dictionary syntax, with OpenFOAM's rules for
// $macros, scoped names, #include directives, #inputMode and #includeFunc.
#include <algorithm>
#include <deque>
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/dictionary/DictionaryData.hpp"

namespace fs = std::filesystem;

namespace pcisph {

// A file name as the user would write it: "./system/./controlDict" reads "system/controlDict".
std::string displayName(const std::string& given)
{
    if (given.empty() || given[0] == '<') return given; // "<string>", "<value of x>"
    // Drop "." segments and doubled slashes; ".." stays as typed.
    std::string out = given[0] == '/' ? "/" : "";
    std::stringstream ss(given);
    for (std::string part; std::getline(ss, part, '/');) {
        if (part.empty() || part == ".") continue;
        if (!out.empty() && out.back() != '/') out += '/';
        out += part;
    }
    return out.empty() ? given : out;
}

namespace {

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }

// Characters that stand alone as punctuation tokens when they begin a token.
bool isPunctChar(char c)
{
    return c == ';' || c == '(' || c == ')' || c == '[' || c == ']' || c == '{' || c == '}' ||
           c == ':' || c == ',' || c == '=' || c == '*' || c == '/';
}

// A character that may continue a word (OpenFOAM's word::valid; '[' and ']' end a word here so
// that dimension sets such as [m^2 s^-1] split cleanly).
bool isWordChar(char c)
{
    return !isSpace(c) && c != '"' && c != '/' && c != ';' && c != '{' && c != '}' && c != '[' &&
           c != ']';
}

bool isNumberChar(char c)
{
    return std::isdigit(static_cast<unsigned char>(c)) || c == '.' || c == 'e' || c == 'E' ||
           c == '+' || c == '-';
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


// Splits text into tokens one at a time, so a huge file is never held as tokens all at once.
class Lexer
{
public:
    Lexer(const std::string& text, std::string fileName) : s_(text), fileName_(std::move(fileName)) {}
    /// The next token; false at the end of the text. Malformed text throws InputError.
    bool next(Token& out);

private:
    const std::string& s_;
    std::string fileName_;
    std::size_t i_ = 0;
    int line_ = 1;
};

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
        if (c == '\n') { ++line; ++i; continue; }
        if (isSpace(c)) { ++i; continue; }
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
                    if (s[j + 1] == '"') { text += '"'; j += 2; continue; }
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
                if (j >= n || s[j] != '}') throw InputError(fileName, line, "unterminated variable '${'", "missing '}'");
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

enum class InputMode { Merge, Overwrite, Protect, Warn, Error };

// Directives we know and refuse: they run code or compute values, which pcisphFoam does not do.
const char* const codeDirectives[] = {"#codeStream", "#calc", "#eval", "#neg", "#if", "#ifeq",
                                      "#else", "#elif", "#endif", "#includeModel", "#message"};

struct Source
{
    std::shared_ptr<const std::string> text;
    std::shared_ptr<const std::string> file; // name for messages
    fs::path path;                           // real path, for relative includes ("" if none)
    bool main = false;                       // offsets refer to the main file's text
    std::size_t pos = 0;                     // index of the current token

    void start() { lexer = std::make_unique<Lexer>(*text, *file); }
    bool atEnd() { return !ensure(pos); }
    const Token& cur() { return tok(pos); }
    Token& tok(std::size_t k)
    {
        ensure(k);
        return buf[k - base];
    }
    /// Tokens before k are not needed any more.
    void discardBefore(std::size_t k)
    {
        while (base < k && !buf.empty()) buf.pop_front(), ++base;
    }

private:
    bool ensure(std::size_t k)
    {
        while (base + buf.size() <= k) {
            Token t;
            if (done || !lexer->next(t)) {
                done = true;
                return false;
            }
            buf.push_back(std::move(t));
        }
        return true;
    }
    std::unique_ptr<Lexer> lexer;
    std::deque<Token> buf; // tokens base, base + 1, ... (a deque keeps references valid)
    std::size_t base = 0;
    bool done = false;
};

class Parser
{
public:
    Parser(const DictionaryReadOptions& opts, fs::path caseDir)
        : opts_(opts), caseDir_(std::move(caseDir))
    {
    }

    void parseFile(Source& src, DictImpl& dict, bool untilEnd, bool fromInclude = false);
    std::vector<std::string>& includes() { return includes_; }
    void pushInclude(const std::string& canonical, const std::string& shown)
    {
        includeStack_.push_back(canonical);
        includeStackNames_.push_back(shown);
    }

private:
    [[noreturn]] void fail(const Source& src, int line, const std::string& msg,
                           const std::string& hint = "") const
    {
        throw InputError(*src.file, line, msg, hint);
    }

    void readEntry(Source& src, DictImpl& dict, bool fromInclude);
    void readValue(Source& src, DictImpl& dict, DictionaryEntry& e);
    void directive(Source& src, DictImpl& dict);
    void addEntry(DictImpl& dict, DictionaryEntry&& e, InputMode mode);
    void mergeInto(DictImpl& dst, DictImpl& src);
    void expandVariable(const Source& src, const DictImpl& dict, const Token& t,
                        std::vector<Token>& out);
    const DictionaryEntry* lookupVariable(const Source& src, const DictImpl& dict, const Token& t,
                                          std::string& name);
    std::string expandString(const Source& src, const DictImpl& dict, const std::string& s, int line);
    void include(Source& src, DictImpl& dict, const Token& d, const fs::path& file,
                 const std::string& shownName, bool optional);
    void includeFunc(Source& src, DictImpl& dict, const Token& d, const std::string& call);
    std::vector<fs::path> etcDirs() const;
    // $variables copy what they name; a chain that doubles at every step ("billion laughs")
    // would exhaust memory, so the copies of one read are bounded.
    void spend(const Source& src, const Token& t, std::size_t n)
    {
        expanded_ += n;
        if (expanded_ > maxExpanded)
            fail(src, t.line, "$variable expansion exceeds " + std::to_string(maxExpanded) + " tokens at '" + t.text + "'",
                 "do $variables double in size from one to the next?");
    }
    static std::size_t treeSize(const DictImpl& d)
    {
        std::size_t n = 0;
        for (const auto& e : d.entries) n += 2 + (e.isDict ? treeSize(DictionaryParser::impl(*e.dict)) : e.tokens.size());
        return n;
    }

    static constexpr std::size_t maxDepth = 500;        // nested dictionaries
    static constexpr std::size_t maxIncludeDepth = 128; // nested #includes
    static constexpr std::size_t maxExpanded = 2000000; // tokens copied by $variables per read
    static constexpr std::size_t maxTokens = 200000000; // tokens in one value
    std::size_t expanded_ = 0;

    const DictionaryReadOptions& opts_;
    fs::path caseDir_;
    InputMode mode_ = InputMode::Merge;
    std::vector<std::string> includes_;
    std::vector<std::string> includeStack_;     // canonical paths being read
    std::vector<std::string> includeStackNames_; // as shown
    // Entries whose value is being read: a $var naming one of them is a recursion.
    std::vector<std::pair<const DictImpl*, std::string>> open_;
};

std::vector<fs::path> Parser::etcDirs() const
{
    if (!opts_.etcDirs.empty()) return opts_.etcDirs;
    std::vector<fs::path> dirs;
    if (const char* env = std::getenv("PCISPH_ETC"); env && *env) {
        std::stringstream ss(env);
        std::string d;
        while (std::getline(ss, d, ':'))
            if (!d.empty()) dirs.emplace_back(d);
    }
#ifdef PCISPH_SOURCE_DIR
    dirs.emplace_back(fs::path(PCISPH_SOURCE_DIR) / "etc");
#endif
    return dirs;
}

void Parser::parseFile(Source& src, DictImpl& dict, bool untilEnd, bool fromInclude)
{
    while (true) {
        if (src.atEnd()) {
            if (!untilEnd)
                fail(src, dict.line, "unterminated dictionary '" + dict.name + "' (missing '}')");
            return;
        }
        const Token& t = src.cur();
        if (t.isPunct('}')) {
            if (untilEnd) fail(src, t.line, "unexpected '}' (no dictionary is open)");
            if (src.main) {
                dict.closeBrace = t.begin;
            }
            ++src.pos;
            return;
        }
        if (t.isPunct(';')) { // OpenFOAM discards spurious ';'
            ++src.pos;
            continue;
        }
        readEntry(src, dict, fromInclude);
    }
}

void Parser::readEntry(Source& src, DictImpl& dict, bool fromInclude)
{
    src.discardBefore(src.pos > 0 ? src.pos - 1 : 0); // the '}' before may still be looked at
    const Token& t = src.cur();
    if (t.kind == TokenKind::Directive) {
        directive(src, dict);
        return;
    }
    if (t.kind == TokenKind::Variable) {
        const Token var = t;
        ++src.pos;
        if (!opts_.expand) {
            DictionaryEntry e;
            e.keyword = var.text;
            e.file = src.file;
            e.line = var.line;
            e.span.valid = src.main;
            e.span.keyBegin = e.span.valueBegin = var.begin;
            e.span.valueEnd = e.span.end = var.end;
            if (!src.atEnd() && src.cur().isPunct(';')) e.span.end = src.cur().end, ++src.pos;
            dict.entries.push_back(std::move(e));
            return;
        }
        std::string name;
        const DictionaryEntry* found = lookupVariable(src, dict, var, name);
        if (!found) {
            // OpenFOAM skips an undefined $name where a keyword belongs (tutorials use it to
            // merge an optional block, e.g. ${_${FOAM_EXECUTABLE}}); say so rather than be silent.
            std::cerr << "warning: undefined variable '" << var.text << "' where a keyword belongs, ignored (as OpenFOAM does) in "
                      << *src.file << " line " << var.line << '\n';
            if (!src.atEnd() && src.cur().isPunct(';')) ++src.pos;
            return;
        }
        if (!src.atEnd() && src.cur().isPunct('{') && !found->isDict && found->tokens.size() == 1) {
            // "$name { ... }": the variable's value is the keyword
            --src.pos;
            Token& k = src.tok(src.pos);
            k.kind = found->tokens[0].kind == TokenKind::String ? TokenKind::String : TokenKind::Word;
            k.text = found->tokens[0].text;
            readEntry(src, dict, fromInclude);
            return;
        }
        if (!found->isDict)
            fail(src, var.line, "'" + var.text + "' stands where a keyword belongs, so it must name a dictionary",
                 "it names an entry with value '" + tokensToText(found->tokens) + "'");
        spend(src, var, treeSize(DictionaryParser::impl(*found->dict)));
        DictionaryEntry copy = *found; // its entries merge into this dictionary
        DictImpl& from = DictionaryParser::impl(*copy.dict);
        for (auto& sub : from.entries) {
            sub.span.valid = false;
            addEntry(dict, std::move(sub), mode_);
        }
        return;
    }
    if (t.kind != TokenKind::Word && t.kind != TokenKind::String)
        fail(src, t.line, "expected a keyword, found '" + tokenToText(t) + "'");

    DictionaryEntry e;
    e.keyword = t.text;
    e.quoted = t.kind == TokenKind::String;
    e.file = src.file;
    e.line = t.line;
    e.span.valid = src.main;
    e.span.keyBegin = t.begin;
    ++src.pos;
    if (src.atEnd())
        fail(src, e.line, "missing value and ';' after keyword '" + e.keyword + "' (end of file)");

    if (src.cur().isPunct('{')) {
        const Token& open = src.cur();
        e.isDict = true;
        e.dict = std::make_unique<Dictionary>();
        DictImpl& sub = DictionaryParser::impl(*e.dict);
        sub.file = src.file;
        sub.line = e.line;
        sub.name = e.keyword;
        sub.parent = &dict;
        sub.openValid = src.main;
        sub.openBrace = open.begin;
        e.span.valueBegin = open.begin;
        ++src.pos;
        if (open_.size() >= maxDepth)
            fail(src, e.line, "dictionaries nested more than " + std::to_string(maxDepth) + " deep");
        open_.emplace_back(&dict, e.keyword);
        parseFile(src, sub, false, fromInclude);
        open_.pop_back();
        const Token& close = src.tok(src.pos - 1);
        e.span.valueEnd = e.span.end = close.end;
        if (!src.main) sub.openValid = false;
    } else {
        open_.emplace_back(&dict, e.keyword);
        readValue(src, dict, e);
        open_.pop_back();
    }
    if (fromInclude && e.keyword == "FoamFile" && &dict == dict.top()) return; // an included header
    addEntry(dict, std::move(e), mode_);
}

void Parser::readValue(Source& src, DictImpl& dict, DictionaryEntry& e)
{
    struct Opener
    {
        char c;
        int line;
    };
    std::vector<Opener> openers;
    bool first = true;
    int lastLine = e.line;
    auto closing = [](char open) { return open == '(' ? ')' : open == '[' ? ']' : '}'; };
    while (true) {
        src.discardBefore(src.pos); // a long list is moved into the entry, not held twice
        if (src.atEnd()) {
            if (!openers.empty()) {
                const Opener o = openers.back();
                fail(src, o.line, std::string("unterminated ") + (o.c == '(' ? "list" : o.c == '[' ? "dimension set" : "block") +
                                      " '" + o.c + "' in the value of '" + e.keyword + "'",
                     std::string("missing '") + closing(o.c) + "'");
            }
            fail(src, lastLine, "missing ';' after the value of '" + e.keyword + "' (end of file reached)");
        }
        Token& t = src.tok(src.pos);
        if (t.kind == TokenKind::Punct) {
            const char c = t.text[0];
            if (c == ';' && openers.empty()) {
                e.span.end = t.end;
                if (first) e.span.valueBegin = e.span.valueEnd = t.begin;
                ++src.pos;
                return;
            }
            if (c == '(' || c == '[' || c == '{') openers.push_back({c, t.line});
            if (c == ')' || c == ']' || c == '}') {
                if (openers.empty()) {
                    if (c == '}')
                        fail(src, lastLine, "missing ';' after the value of '" + e.keyword + "'",
                             "found '}' at line " + std::to_string(t.line));
                    fail(src, t.line, std::string("unexpected '") + c + "' in the value of '" + e.keyword + "'",
                         "no list is open");
                }
                const char want = closing(openers.back().c);
                if (c != want)
                    fail(src, t.line, std::string("'") + c + "' does not close '" + openers.back().c +
                                          "' opened at line " + std::to_string(openers.back().line),
                         std::string("expected '") + want + "'");
                openers.pop_back();
            }
        }
        if (first) e.span.valueBegin = t.begin;
        first = false;
        e.span.valueEnd = t.end;
        lastLine = t.line;
        if (opts_.expand && t.kind == TokenKind::Variable) {
            expandVariable(src, dict, t, e.tokens);
        } else if (opts_.expand && t.kind == TokenKind::Directive) {
            fail(src, t.line, "unsupported directive '" + t.text + "' in the value of '" + e.keyword + "'",
                 "pcisphFoam does not evaluate code or expressions in dictionaries; write the value out");
        } else {
            e.tokens.push_back(std::move(t));
        }
        ++src.pos;
        if (e.tokens.size() > maxTokens)
            fail(src, e.line, "the value of '" + e.keyword + "' holds more than " + std::to_string(maxTokens) + " tokens");
    }
}

void Parser::addEntry(DictImpl& dict, DictionaryEntry&& e, InputMode mode)
{
    DictionaryEntry* old = dict.findExact(e.keyword);
    if (!old) {
        dict.entries.push_back(std::move(e));
        if (dict.entries.back().isDict) DictionaryParser::impl(*dict.entries.back().dict).parent = &dict;
        return;
    }
    switch (mode) {
    case InputMode::Merge:
        if (old->isDict && e.isDict) {
            mergeInto(DictionaryParser::impl(*old->dict), DictionaryParser::impl(*e.dict));
            return;
        }
        [[fallthrough]];
    case InputMode::Overwrite:
        *old = std::move(e);
        if (old->isDict) DictionaryParser::impl(*old->dict).parent = &dict;
        return;
    case InputMode::Protect:
        return;
    case InputMode::Warn:
        std::cerr << "warning: duplicate keyword '" << e.keyword << "' ignored (#inputMode warn) in "
                  << *e.file << " line " << e.line << "; first given in " << *old->file << " line "
                  << old->line << '\n';
        return;
    case InputMode::Error:
        throw InputError(*e.file, e.line, "duplicate keyword '" + e.keyword + "' (#inputMode error)",
                         "first given in " + *old->file + " line " + std::to_string(old->line));
    }
}

void Parser::mergeInto(DictImpl& dst, DictImpl& src)
{
    for (auto& e : src.entries) addEntry(dst, std::move(e), InputMode::Merge);
    src.entries.clear();
}

const DictionaryEntry* Parser::lookupVariable(const Source& src, const DictImpl& dict, const Token& t,
                                              std::string& name)
{
    name = t.text.substr(1);
    if (name.size() >= 2 && name.front() == '{' && name.back() == '}') name = name.substr(1, name.size() - 2);
    if (name.empty()) fail(src, t.line, "'$' without a variable name");
    if (name.size() > 1000) fail(src, t.line, "variable name longer than 1000 characters");
    if (name.find('$') != std::string::npos) {
        // ${:$model} and ${_${name}}: inner variables first
        try {
            name = expandString(src, dict, name, t.line);
        } catch (const InputError&) {
            return nullptr;
        }
    }
    const DictionaryEntry* e = dict.findScoped(name, true, false);
    if (e) return e;
    // Not found: is it the entry being defined (or one enclosing it)?
    if (name.find_first_of(".:/") != std::string::npos) return nullptr;
    for (const auto& open : open_) {
        const std::string& key = open.second;
        if (key == name) {
            fail(src, t.line, "recursive variable '" + t.text + "': it refers to the entry '" + key +
                                  "' that is being defined",
                 "a $variable can only refer to an entry defined before it");
        }
    }
    return nullptr;
}

void Parser::expandVariable(const Source& src, const DictImpl& dict, const Token& t, std::vector<Token>& out)
{
    std::string name;
    const DictionaryEntry* e = lookupVariable(src, dict, t, name);
    if (e) {
        spend(src, t, e->isDict ? treeSize(DictionaryParser::impl(*e->dict)) : e->tokens.size());
        if (e->isDict) {
            std::vector<Token> toks = DictionaryParser::lex(dictContentsText(DictionaryParser::impl(*e->dict)), *src.file);
            for (auto& k : toks) k.line = t.line, k.begin = t.begin, k.end = t.end, out.push_back(std::move(k));
        } else {
            for (Token k : e->tokens) k.line = t.line, k.begin = t.begin, k.end = t.end, out.push_back(std::move(k));
        }
        return;
    }
    std::string envValue;
    if (name == "FOAM_CASE") envValue = caseDir_.string();
    else if (name == "FOAM_CASENAME") envValue = caseDir_.filename().string();
    else if (const char* env = std::getenv(name.c_str())) envValue = env;
    else
        fail(src, t.line, "undefined variable '" + t.text + "'",
             "no entry '" + name + "' is defined before this line, nor an environment variable");
    std::vector<Token> toks;
    try {
        toks = DictionaryParser::lex(envValue, *src.file);
    } catch (const InputError&) {
        toks.clear();
        Token s;
        s.kind = TokenKind::String;
        s.text = envValue;
        toks.push_back(s);
    }
    for (auto& k : toks) k.line = t.line, k.begin = t.begin, k.end = t.end, out.push_back(std::move(k));
}

std::string Parser::expandString(const Source& src, const DictImpl& dict, const std::string& s, int line)
{
    std::string out;
    for (std::size_t i = 0; i < s.size();) {
        if (s[i] == '<') {
            const std::size_t close = s.find('>', i);
            if (close != std::string::npos) {
                const std::string tag = s.substr(i + 1, close - i - 1);
                if (tag == "case") { out += caseDir_.string(); i = close + 1; continue; }
                if (tag == "system" || tag == "constant") { out += (caseDir_ / tag).string(); i = close + 1; continue; }
                if (tag == "etc") {
                    const auto dirs = etcDirs();
                    out += dirs.empty() ? std::string("etc") : dirs.front().string();
                    i = close + 1;
                    continue;
                }
            }
        }
        if (s[i] == '~' && i == 0) {
            const char* home = std::getenv("HOME");
            out += home ? home : "";
            ++i;
            continue;
        }
        if (s[i] == '$' && i + 1 < s.size()) {
            std::size_t j = i + 1;
            std::string name;
            if (s[j] == '{') {
                const std::size_t close = s.find('}', j);
                if (close == std::string::npos) fail(src, line, "unterminated '${' in '" + s + "'");
                name = s.substr(j + 1, close - j - 1);
                j = close + 1;
            } else {
                while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '_')) ++j;
                name = s.substr(i + 1, j - i - 1);
            }
            if (name.empty()) { out += s[i++]; continue; }
            if (const DictionaryEntry* e = dict.findScoped(name, true, false); e && !e->isDict) {
                std::string v;
                for (const auto& k : e->tokens) v += (v.empty() ? "" : " ") + (k.kind == TokenKind::String ? k.text : tokenToText(k));
                out += v;
            } else if (name == "FOAM_CASE") out += caseDir_.string();
            else if (name == "FOAM_CASENAME") out += caseDir_.filename().string();
            else if (const char* env = std::getenv(name.c_str())) out += env;
            else fail(src, line, "undefined variable '$" + name + "' in '" + s + "'");
            i = j;
            continue;
        }
        out += s[i++];
    }
    return out;
}

std::string readWholeFile(const fs::path& p, const std::string& shown, int line, const std::string& from)
{
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
        if (from.empty()) throw InputError(shown, 0, "expected a dictionary file, found a directory");
        throw InputError(from, line, "cannot include '" + shown + "': it is a directory");
    }
    if (fs::exists(p, ec) && !fs::is_regular_file(p, ec)) {
        if (from.empty()) throw InputError(shown, 0, "expected a dictionary file, found a device or other special file");
        throw InputError(from, line, "cannot include '" + shown + "': not a regular file");
    }
    if (fs::exists(p, ec) && fs::file_size(p, ec) > (std::uintmax_t(1) << 30)) {
        if (from.empty()) throw InputError(shown, 0, "dictionary file larger than 1 GiB");
        throw InputError(from, line, "cannot include '" + shown + "': larger than 1 GiB");
    }
    std::ifstream in(p, std::ios::binary);
    if (!in) {
        if (from.empty()) throw InputError(shown, 0, "cannot open dictionary file (no such file or not readable)");
        throw InputError(from, line, "cannot open included file '" + shown + "'");
    }
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void Parser::include(Source& src, DictImpl& dict, const Token& d, const fs::path& file,
                     const std::string& shownName, bool optional)
{
    std::error_code ec;
    if (!fs::exists(file, ec)) {
        if (optional) return;
        fail(src, d.line, "cannot open included file '" + shownName + "' (" + d.text + ")",
             "no such file: " + file.string());
    }
    const std::string canon = fs::weakly_canonical(file, ec).string();
    for (std::size_t k = 0; k < includeStack_.size(); ++k) {
        if (includeStack_[k] == canon) {
            std::string chain;
            for (std::size_t m = k; m < includeStackNames_.size(); ++m) chain += includeStackNames_[m] + " -> ";
            chain += shownName;
            fail(src, d.line, "#include cycle: " + chain);
        }
    }
    if (includeStack_.size() > maxIncludeDepth)
        fail(src, d.line, "#include nested more than " + std::to_string(maxIncludeDepth) + " deep");
    includes_.push_back(shownName);
    Source inc;
    inc.text = std::make_shared<const std::string>(readWholeFile(file, shownName, d.line, *src.file));
    inc.file = std::make_shared<const std::string>(shownName);
    inc.path = file;
    inc.main = false;
    inc.start();
    includeStack_.push_back(canon);
    includeStackNames_.push_back(shownName);
    parseFile(inc, dict, true, true);
    includeStack_.pop_back();
    includeStackNames_.pop_back();
}

// "probes(fields=(p U), name=x)" -> name and the top-level comma-separated arguments.
void splitCall(const std::string& call, std::string& name, std::vector<std::string>& args)
{
    const std::size_t open = call.find('(');
    name = call.substr(0, open);
    args.clear();
    if (open == std::string::npos) return;
    const std::size_t close = call.rfind(')');
    const std::string inner = call.substr(open + 1, (close == std::string::npos ? call.size() : close) - open - 1);
    int depth = 0;
    std::string cur;
    for (char c : inner) {
        if (c == '(') ++depth;
        if (c == ')') --depth;
        if (c == ',' && depth == 0) {
            args.push_back(cur);
            cur.clear();
        } else {
            cur += c;
        }
    }
    args.push_back(cur);
    for (auto& a : args) {
        const auto b = a.find_first_not_of(" \t");
        const auto e = a.find_last_not_of(" \t");
        a = b == std::string::npos ? "" : a.substr(b, e - b + 1);
    }
    args.erase(std::remove(args.begin(), args.end(), std::string()), args.end());
}

fs::path findFunctionFile(const fs::path& dir, const std::string& name)
{
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) return {};
    std::vector<fs::path> hits;
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator(); it.increment(ec)) {
        if (ec) break;
        if (it->is_regular_file(ec) && it->path().filename() == name) hits.push_back(it->path());
    }
    std::sort(hits.begin(), hits.end());
    return hits.empty() ? fs::path() : hits.front();
}

void Parser::includeFunc(Source& src, DictImpl& dict, const Token& d, const std::string& callIn)
{
    std::string call;
    for (char c : callIn)
        if (c != '"') call += c;
    std::string name;
    std::vector<std::string> args;
    splitCall(call, name, args);
    if (name.empty()) fail(src, d.line, "#includeFunc expects a function name, e.g. #includeFunc probes");

    fs::path file;
    std::error_code ec;
    if (fs::is_regular_file(caseDir_ / "system" / name, ec)) file = caseDir_ / "system" / name;
    const auto dirs = etcDirs();
    for (const char* sub : {"caseDicts/functions", "caseDicts/postProcessing"}) {
        for (const auto& etc : dirs) {
            if (file.empty()) file = findFunctionFile(etc / sub, name);
        }
    }
    if (file.empty()) {
        std::string where = "system/";
        for (const auto& etc : dirs) where += ", " + (etc / "caseDicts/functions").string();
        fail(src, d.line, "#includeFunc: no function '" + name + "'", "searched " + where);
    }
    const std::string shown = file.string();
    const std::string canon = fs::weakly_canonical(file, ec).string();
    if (std::find(includeStack_.begin(), includeStack_.end(), canon) != includeStack_.end())
        fail(src, d.line, "#include cycle through #includeFunc " + name);
    includes_.push_back(shown);

    // The function file is read on its own (as OpenFOAM does), then the arguments are applied.
    Dictionary funcs;
    DictImpl& top = DictionaryParser::impl(funcs);
    {
        Source inc;
        inc.text = std::make_shared<const std::string>(readWholeFile(file, shown, d.line, *src.file));
        inc.file = std::make_shared<const std::string>(shown);
        inc.path = file;
        inc.start();
        top.file = inc.file;
        includeStack_.push_back(canon);
        includeStackNames_.push_back(shown);
        const InputMode saved = mode_;
        mode_ = InputMode::Merge;
        auto savedOpen = std::move(open_);
        open_.clear();
        parseFile(inc, top, true, true);
        open_ = std::move(savedOpen);
        mode_ = saved;
        includeStack_.pop_back();
        includeStackNames_.pop_back();
    }
    DictionaryEntry* own = top.findExact(name);
    Dictionary funcDict;
    if (own && own->isDict) funcDict = *own->dict;
    else funcDict = funcs;
    DictImpl& f = DictionaryParser::impl(funcDict);
    f.entries.erase(std::remove_if(f.entries.begin(), f.entries.end(),
                                   [](const DictionaryEntry& e) { return e.keyword == "FoamFile"; }),
                    f.entries.end());

    std::vector<std::string> positional;
    for (const auto& a : args) {
        int depth = 0;
        std::size_t eq = std::string::npos;
        for (std::size_t k = 0; k < a.size(); ++k) {
            if (a[k] == '(') ++depth;
            if (a[k] == ')') --depth;
            if (a[k] == '=' && depth == 0) { eq = k; break; }
        }
        if (eq == std::string::npos) positional.push_back(a);
        else {
            std::string key = a.substr(0, eq), value = a.substr(eq + 1);
            key.erase(key.find_last_not_of(" \t") + 1);
            try {
                funcDict.set(key, value);
            } catch (const InputError& err) {
                fail(src, d.line, "#includeFunc " + name + ": bad argument '" + a + "': " + err.message());
            }
        }
    }
    if (!positional.empty()) {
        std::string list = "(";
        for (const auto& p : positional) list += (list.size() > 1 ? " " : "") + p;
        list += ")";
        // As OpenFOAM: the fields named go to 'fields', a single one to 'field' too.
        if (funcDict.found("objects")) {
            funcDict.set("objects", list);
        } else {
            if (positional.size() == 1 && funcDict.found("field")) funcDict.set("field", positional[0]);
            funcDict.set("fields", list);
        }
    }
    // The entry is named after the call, as OpenFOAM names it: "probes", "mag(U)".
    std::string entryName;
    for (char c : callIn)
        if (!isSpace(c) && c != '"' && c != '\'' && c != '/' && c != ';' && c != '{' && c != '}') entryName += c;
    DictionaryEntry e;
    e.keyword = entryName;
    e.file = src.file;
    e.line = d.line;
    e.isDict = true;
    e.dict = std::make_unique<Dictionary>(std::move(funcDict));
    DictImpl& sub = DictionaryParser::impl(*e.dict);
    sub.name = entryName;
    sub.line = d.line;
    sub.file = src.file;
    sub.openValid = false;
    addEntry(dict, std::move(e), InputMode::Merge);
}

void Parser::directive(Source& src, DictImpl& dict)
{
    const Token d = src.cur();
    ++src.pos;
    const std::string& name = d.text;

    auto keepVerbatim = [&](std::size_t firstArg) {
        // With expansion off (sphDictionary edits) the directive stays an entry of its own.
        DictionaryEntry e;
        e.keyword = name;
        e.file = src.file;
        e.line = d.line;
        e.span.valid = src.main;
        e.span.keyBegin = d.begin;
        e.span.valueBegin = firstArg < src.pos ? src.tok(firstArg).begin : d.end;
        e.span.valueEnd = e.span.end = src.pos > firstArg ? src.tok(src.pos - 1).end : d.end;
        for (std::size_t k = firstArg; k < src.pos; ++k) e.tokens.push_back(src.tok(k));
        dict.entries.push_back(std::move(e));
    };

    const bool isInclude = name == "#include" || name == "#includeIfPresent" || name == "#sinclude" ||
                           name == "#includeEtc" || name == "#sincludeEtc" || name == "#includeIfPresentEtc";
    if (isInclude) {
        if (src.atEnd() || (src.cur().kind != TokenKind::String && src.cur().kind != TokenKind::Word &&
                            src.cur().kind != TokenKind::Variable))
            fail(src, d.line, name + " expects a file name in quotes, e.g. " + name + " \"file\"");
        const Token arg = src.cur();
        const std::size_t firstArg = src.pos;
        ++src.pos;
        if (!opts_.expand) {
            keepVerbatim(firstArg);
            return;
        }
        const bool optional = name == "#includeIfPresent" || name == "#sinclude" || name == "#sincludeEtc" ||
                              name == "#includeIfPresentEtc";
        const std::string given = expandString(src, dict, arg.text, d.line);
        if (name.find("Etc") != std::string::npos) {
            fs::path p(given);
            if (p.is_absolute()) {
                include(src, dict, d, p, given, optional);
                return;
            }
            const auto dirs = etcDirs();
            for (const auto& dir : dirs) {
                std::error_code ec;
                if (fs::exists(dir / p, ec)) {
                    include(src, dict, d, dir / p, (dir / p).lexically_normal().string(), optional);
                    return;
                }
            }
            if (optional) return;
            std::string where;
            for (const auto& dir : dirs) where += (where.empty() ? "" : ", ") + dir.string();
            fail(src, d.line, name + ": cannot find '" + given + "'", "searched " + where);
        }
        fs::path p(given);
        fs::path real = p;
        std::string shown = given;
        if (p.is_relative()) {
            const fs::path baseReal = src.path.empty() ? fs::path() : src.path.parent_path();
            real = baseReal / p;
            shown = displayName((fs::path(*src.file).parent_path() / p).lexically_normal().string());
        }
        include(src, dict, d, real, shown, optional);
        return;
    }
    if (name == "#includeFunc") {
        // The call runs to the end of the line: #includeFunc probes(fields=(p U))
        const std::size_t firstArg = src.pos;
        int depth = 0;
        while (!src.atEnd() && src.cur().line == d.line) {
            const Token& t = src.cur();
            if (t.isPunct('(')) ++depth;
            if (t.isPunct(')')) --depth;
            if (depth <= 0 && (t.isPunct('}') || t.isPunct(';'))) break; // the enclosing dictionary's
            ++src.pos;
        }
        if (!opts_.expand) {
            keepVerbatim(firstArg);
            return;
        }
        std::string call;
        for (std::size_t k = firstArg; k < src.pos; ++k) {
            const Token& t = src.tok(k);
            if (t.isPunct(';')) break;
            call += src.text->substr(t.begin, t.end - t.begin);
            if (k + 1 < src.pos) call += src.text->substr(t.end, src.tok(k + 1).begin - t.end);
        }
        includeFunc(src, dict, d, call);
        return;
    }
    if (name == "#remove") {
        const std::size_t firstArg = src.pos;
        std::vector<Token> keys;
        if (!src.atEnd() && src.cur().isPunct('(')) {
            ++src.pos;
            while (!src.atEnd() && !src.cur().isPunct(')')) keys.push_back(src.tok(src.pos++));
            if (src.atEnd()) fail(src, d.line, "unterminated list after #remove (missing ')')");
            ++src.pos;
        } else if (!src.atEnd() && (src.cur().kind == TokenKind::Word || src.cur().kind == TokenKind::String)) {
            keys.push_back(src.tok(src.pos++));
        } else {
            fail(src, d.line, "#remove expects a keyword or a list of keywords");
        }
        if (!opts_.expand) {
            keepVerbatim(firstArg);
            return;
        }
        for (const Token& k : keys) {
            auto& es = dict.entries;
            if (k.kind == TokenKind::String) {
                DictionaryEntry pattern;
                pattern.keyword = k.text;
                pattern.quoted = true;
                es.erase(std::remove_if(es.begin(), es.end(),
                                        [&](const DictionaryEntry& e) { return e.keyword == k.text || pattern.patternMatches(e.keyword); }),
                         es.end());
            } else {
                es.erase(std::remove_if(es.begin(), es.end(), [&](const DictionaryEntry& e) { return e.keyword == k.text; }),
                         es.end());
            }
        }
        return;
    }
    if (name == "#inputMode") {
        if (src.atEnd() || src.cur().kind != TokenKind::Word)
            fail(src, d.line, "#inputMode expects one of merge, overwrite, protect, warn, error, default");
        const Token m = src.cur();
        const std::size_t firstArg = src.pos;
        ++src.pos;
        if (!opts_.expand) {
            keepVerbatim(firstArg);
            return;
        }
        if (m.text == "merge" || m.text == "default") mode_ = InputMode::Merge;
        else if (m.text == "overwrite") mode_ = InputMode::Overwrite;
        else if (m.text == "protect") mode_ = InputMode::Protect;
        else if (m.text == "warn") mode_ = InputMode::Warn;
        else if (m.text == "error") mode_ = InputMode::Error;
        else
            fail(src, m.line, "unknown #inputMode '" + m.text + "'",
                 "expected one of merge, overwrite, protect, warn, error, default");
        return;
    }
    for (const char* c : codeDirectives) {
        if (name == c)
            fail(src, d.line, "unsupported directive '" + name + "'",
                 "pcisphFoam does not evaluate code or expressions in dictionaries; write the value out");
    }
    fail(src, d.line, "unknown directive '" + name + "'",
         "supported: #include, #includeIfPresent, #sinclude, #includeEtc, #includeFunc, #remove, #inputMode");
}

fs::path deduceCaseDir(const fs::path& file)
{
    std::error_code ec;
    fs::path dir = fs::absolute(file, ec).parent_path();
    fs::path p = dir;
    for (int k = 0; k < 4 && !p.empty(); ++k) {
        if (fs::is_directory(p / "system", ec)) return p;
        if (p == p.parent_path()) break;
        p = p.parent_path();
    }
    return dir.parent_path();
}

} // namespace

std::vector<Token> DictionaryParser::lex(const std::string& s, const std::string& fileName)
{
    std::vector<Token> toks;
    Lexer lexer(s, fileName);
    Token t;
    while (lexer.next(t)) toks.push_back(std::move(t));
    return toks;
}

Dictionary DictionaryParser::parse(const std::string& text, const std::string& fileNameIn,
                                   const fs::path& path, const DictionaryReadOptions& opts)
{
    const std::string fileName = displayName(fileNameIn);
    fs::path caseDir = opts.caseDir;
    if (caseDir.empty()) caseDir = path.empty() ? fs::current_path() : deduceCaseDir(path);
    Parser parser(opts, caseDir);
    Source src;
    src.text = std::make_shared<const std::string>(text);
    src.file = std::make_shared<const std::string>(fileName);
    src.path = path;
    src.main = true;
    src.start();
    Dictionary d;
    DictImpl& top = impl(d);
    top.file = src.file;
    top.openValid = true;
    if (!path.empty()) {
        std::error_code ec;
        parser.pushInclude(fs::weakly_canonical(path, ec).string(), fileName);
    }
    parser.parseFile(src, top, true);
    top.includes = std::move(parser.includes());
    return d;
}

Dictionary Dictionary::read(const fs::path& file, const DictionaryReadOptions& opts)
{
    const std::string shown = displayName(file.string());
    const std::string text = readWholeFile(file, shown, 0, "");
    return DictionaryParser::parse(text, shown, file, opts);
}

Dictionary Dictionary::parse(const std::string& text, const std::string& fileName, const DictionaryReadOptions& opts)
{
    return DictionaryParser::parse(text, fileName, fs::path(), opts);
}

} // namespace pcisph
