// DictionaryParser: reads a dictionary's entries, sub-dictionaries and values with OpenFOAM's
// merge rules (#inputMode), and the library's entry points Dictionary::read and ::parse.
#include "core/dictionary/DictionaryReader.hpp"

#include <cstdlib>
#include <iostream>
#include <sstream>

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

} // namespace pcisph

namespace pcisph::dictionaryReading {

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
    // OpenFOAM's own etc/ after ours, so that a user's dictionaries that include its
    // caseDicts read here too: $FOAM_ETC, else $WM_PROJECT_DIR/etc (as OpenFOAM's
    // etcFiles search its project folder).
    if (const char* foamEtc = std::getenv("FOAM_ETC"); foamEtc && *foamEtc) dirs.emplace_back(foamEtc);
    else if (const char* project = std::getenv("WM_PROJECT_DIR"); project && *project)
        dirs.emplace_back(fs::path(project) / "etc");
    return dirs;
}

void Parser::parseFile(Source& src, DictImpl& dict, bool untilEnd, bool fromInclude)
{
    while (true) {
        if (src.atEnd()) {
            if (!untilEnd) fail(src, dict.line, "unterminated dictionary '" + dict.name + "' (missing '}')");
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
            std::cerr << "warning: undefined variable '" << var.text
                      << "' where a keyword belongs, ignored (as OpenFOAM does) in " << *src.file << " line "
                      << var.line << '\n';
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
    if (src.atEnd()) fail(src, e.line, "missing value and ';' after keyword '" + e.keyword + "' (end of file)");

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
                fail(src, o.line,
                     std::string("unterminated ") +
                         (o.c == '('   ? "list"
                          : o.c == '[' ? "dimension set"
                                       : "block") +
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
                    fail(src, t.line,
                         std::string("'") + c + "' does not close '" + openers.back().c + "' opened at line " +
                             std::to_string(openers.back().line),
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
            fail(src, e.line,
                 "the value of '" + e.keyword + "' holds more than " + std::to_string(maxTokens) + " tokens");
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
    case InputMode::Protect: return;
    case InputMode::Warn:
        std::cerr << "warning: duplicate keyword '" << e.keyword << "' ignored (#inputMode warn) in " << *e.file
                  << " line " << e.line << "; first given in " << *old->file << " line " << old->line << '\n';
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

} // namespace pcisph::dictionaryReading

namespace pcisph {

using dictionaryReading::Parser;
using dictionaryReading::readWholeFile;
using dictionaryReading::Source;

namespace {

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

Dictionary DictionaryParser::parse(const std::string& text, const std::string& fileNameIn, const fs::path& path,
                                   const DictionaryReadOptions& opts)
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
