// The dictionary reader's state (internal to the dictionary library): the token source of one
// file, and the parser that builds the tree from it with OpenFOAM's rules for $macros, scoped
// names, #include directives, #inputMode and #includeFunc. Its member functions are defined
// by job: DictionaryParser.cpp (entries and values), DictionaryExpansion.cpp ($variables),
// DictionaryIncludes.cpp (#include, #includeFunc) and DictionaryDirectives.cpp (the rest).
#pragma once

#include <cstddef>
#include <deque>
#include <filesystem>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/dictionary/DictionaryData.hpp"
#include "core/dictionary/DictionaryLexer.hpp"

namespace pcisph::dictionaryReading {

namespace fs = std::filesystem;

enum class InputMode { Merge, Overwrite, Protect, Warn, Error };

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
    Parser(const DictionaryReadOptions& opts, fs::path caseDir) : opts_(opts), caseDir_(std::move(caseDir)) {}

    void parseFile(Source& src, DictImpl& dict, bool untilEnd, bool fromInclude = false);
    std::vector<std::string>& includes() { return includes_; }
    void pushInclude(const std::string& canonical, const std::string& shown)
    {
        includeStack_.push_back(canonical);
        includeStackNames_.push_back(shown);
    }

private:
    [[noreturn]] void fail(const Source& src, int line, const std::string& msg, const std::string& hint = "") const
    {
        throw InputError(*src.file, line, msg, hint);
    }

    void readEntry(Source& src, DictImpl& dict, bool fromInclude);
    void readValue(Source& src, DictImpl& dict, DictionaryEntry& e);
    void directive(Source& src, DictImpl& dict);
    void addEntry(DictImpl& dict, DictionaryEntry&& e, InputMode mode);
    void mergeInto(DictImpl& dst, DictImpl& src);
    void expandVariable(const Source& src, const DictImpl& dict, const Token& t, std::vector<Token>& out);
    const DictionaryEntry* lookupVariable(const Source& src, const DictImpl& dict, const Token& t, std::string& name);
    std::string expandString(const Source& src, const DictImpl& dict, const std::string& s, int line);
    void include(Source& src, DictImpl& dict, const Token& d, const fs::path& file, const std::string& shownName,
                 bool optional);
    void includeFunc(Source& src, DictImpl& dict, const Token& d, const std::string& call);
    std::vector<fs::path> etcDirs() const;
    // $variables copy what they name; a chain that doubles at every step ("billion laughs")
    // would exhaust memory, so the copies of one read are bounded.
    void spend(const Source& src, const Token& t, std::size_t n)
    {
        expanded_ += n;
        if (expanded_ > maxExpanded)
            fail(src, t.line,
                 "$variable expansion exceeds " + std::to_string(maxExpanded) + " tokens at '" + t.text + "'",
                 "do $variables double in size from one to the next?");
    }
    static std::size_t treeSize(const DictImpl& d)
    {
        std::size_t n = 0;
        for (const auto& e : d.entries)
            n += 2 + (e.isDict ? treeSize(DictionaryParser::impl(*e.dict)) : e.tokens.size());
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
    std::vector<std::string> includeStack_;      // canonical paths being read
    std::vector<std::string> includeStackNames_; // as shown
    // Entries whose value is being read: a $var naming one of them is a recursion.
    std::vector<std::pair<const DictImpl*, std::string>> open_;
};

/// The whole of a dictionary file p, shown as shown in messages. from and line name the
/// #include that asks for it ("" for the main file).
std::string readWholeFile(const fs::path& p, const std::string& shown, int line, const std::string& from);

} // namespace pcisph::dictionaryReading
