// The #directives in keyword position: #include and its variants, #includeFunc, #remove,
// #inputMode, and the code-running ones pcisphFoam refuses.
#include "core/dictionary/DictionaryReader.hpp"

#include <algorithm>

namespace pcisph::dictionaryReading {

namespace {

// Directives we know and refuse: they run code or compute values, which pcisphFoam does not do.
const char* const codeDirectives[] = {"#codeStream", "#calc", "#eval",  "#neg",          "#if",     "#ifeq",
                                      "#else",       "#elif", "#endif", "#includeModel", "#message"};

} // namespace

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
                                        [&](const DictionaryEntry& e) {
                                            return e.keyword == k.text || pattern.patternMatches(e.keyword);
                                        }),
                         es.end());
            } else {
                es.erase(
                    std::remove_if(es.begin(), es.end(), [&](const DictionaryEntry& e) { return e.keyword == k.text; }),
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

} // namespace pcisph::dictionaryReading
