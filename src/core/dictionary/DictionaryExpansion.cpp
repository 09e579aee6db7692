// The expansion of $variables in values and keywords, and of $name, ${name}, <case>, <etc>
// and ~ in file names, with OpenFOAM's scoped look-up and the environment as fallback.
#include "core/dictionary/DictionaryReader.hpp"

#include <cctype>
#include <cstdlib>

namespace pcisph::dictionaryReading {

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
            fail(src, t.line,
                 "recursive variable '" + t.text + "': it refers to the entry '" + key + "' that is being defined",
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
            std::vector<Token> toks = DictionaryParser::lex(dictContentsText(DictionaryParser::impl(*e->dict)),
                                                            *src.file);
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
                if (tag == "case") {
                    out += caseDir_.string();
                    i = close + 1;
                    continue;
                }
                if (tag == "system" || tag == "constant") {
                    out += (caseDir_ / tag).string();
                    i = close + 1;
                    continue;
                }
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
            if (name.empty()) {
                out += s[i++];
                continue;
            }
            if (const DictionaryEntry* e = dict.findScoped(name, true, false); e && !e->isDict) {
                std::string v;
                for (const auto& k : e->tokens)
                    v += (v.empty() ? "" : " ") + (k.kind == TokenKind::String ? k.text : tokenToText(k));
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

} // namespace pcisph::dictionaryReading
