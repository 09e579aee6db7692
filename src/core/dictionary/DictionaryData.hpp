// DictionaryData: the internal representation behind Dictionary (tokens, entries, the tree),
// shared by the lexer, the parser, the typed look-ups and the source-preserving editor.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <regex>
#include <string>
#include <vector>

#include "core/dictionary/Dictionary.hpp"

namespace pcisph {

/// Kinds of token in OpenFOAM's dictionary syntax.
enum class TokenKind {
    Word,      ///< a bare word: fixedValue, div(phi,U), yes
    String,    ///< a quoted string; text holds the unquoted content
    Number,    ///< a number; text holds it as written
    Punct,     ///< one of ; ( ) [ ] { } : , = * / + -
    Variable,  ///< $name, $a.b, ${..b}; text holds it with the '$'
    Directive, ///< #include and friends; text holds it with the '#'
    Verbatim   ///< #{ ... #}; text holds the content between the markers
};

/// A token with its place in the source (offsets are bytes into the text it was lexed from).
struct Token
{
    TokenKind kind = TokenKind::Word;
    std::string text;
    int line = 0;
    std::size_t begin = 0; ///< offset of the first character
    std::size_t end = 0;   ///< offset one past the last character

    bool isPunct(char c) const { return kind == TokenKind::Punct && text.size() == 1 && text[0] == c; }
};

/// Where an entry sits in the main file's text (for edits that keep everything else).
struct SourceSpan
{
    bool valid = false;         ///< false when the entry came from an #include or a $macro
    std::size_t keyBegin = 0;   ///< offset of the keyword
    std::size_t valueBegin = 0; ///< offset of the first value token (the '{' of a dictionary)
    std::size_t valueEnd = 0;   ///< offset one past the last value token (the '}')
    std::size_t end = 0;        ///< offset one past the terminating ';' (or the '}')
};

/// One keyword and its value: a sub-dictionary or a token stream.
class DictionaryEntry
{
public:
    std::string keyword;
    bool quoted = false; ///< written in quotes: also matches as a regular expression
    std::shared_ptr<const std::string> file;
    int line = 0;
    bool isDict = false;
    std::vector<Token> tokens; ///< the value of a primitive entry (without the ';')
    std::unique_ptr<Dictionary> dict;
    SourceSpan span;

    DictionaryEntry() = default;
    DictionaryEntry(const DictionaryEntry& o);
    DictionaryEntry& operator=(const DictionaryEntry& o);
    DictionaryEntry(DictionaryEntry&&) noexcept = default;
    DictionaryEntry& operator=(DictionaryEntry&&) noexcept = default;

    /// Whether this entry's keyword, as a regular expression, matches the whole of name.
    bool patternMatches(const std::string& name) const;

private:
    mutable std::shared_ptr<std::regex> regex_; // compiled lazily; null when not a valid regex
    mutable bool regexTried_ = false;
};

struct Dictionary::Impl
{
    std::shared_ptr<const std::string> file; ///< the file this dictionary was read from
    int line = 0;                            ///< line of the opening '{' (0 at top level)
    std::string name;                        ///< keyword in the parent ("" at top level)
    std::string scope;                       ///< scoped name when copied out of its parent
    const Impl* parent = nullptr;
    std::vector<DictionaryEntry> entries;
    bool openValid = false;            ///< the braces below are offsets into the main file
    std::size_t openBrace = 0;         ///< offset of '{'
    std::size_t closeBrace = 0;        ///< offset of '}'
    std::vector<std::string> includes; ///< files read through #include (top level only)

    /// The exact keyword (no pattern matching); null when absent.
    DictionaryEntry* findExact(const std::string& keyword);
    const DictionaryEntry* findExact(const std::string& keyword) const;
    /// The exact keyword, else the last quoted keyword whose pattern matches (OpenFOAM's rule).
    /// With patterns false only exact keywords match.
    const DictionaryEntry* find(const std::string& keyword, bool patterns = true) const;
    /// Looks up in this dictionary, then its parents.
    const DictionaryEntry* findRecursive(const std::string& keyword, bool patterns = true) const;
    /// OpenFOAM's scoped look-up: a.b.c, .a (this), ..a (parent), :a.b (top), a/b, ../a, /a/b.
    /// $variables look up without patterns (as OpenFOAM does: in boundaryField { ".*" {..} }
    /// $internalField must not find the ".*" entry).
    const DictionaryEntry* findScoped(const std::string& scoped, bool recursive, bool patterns = true) const;
    const Impl* top() const;
    std::string scopedName() const;
};

/// Reads dictionaries (the lexer in DictionaryLexer.hpp, the reader in DictionaryReader.hpp)
/// and gives the library's other parts access to a Dictionary's representation.
class DictionaryParser
{
public:
    using Impl = Dictionary::Impl;
    static Impl& impl(Dictionary& d) { return *d.impl_; }
    static const Impl& impl(const Dictionary& d) { return *d.impl_; }

    /// Parses text as the contents of a file called fileName (as given, for messages);
    /// path is where relative #include paths start ("" for text without a file).
    static Dictionary parse(const std::string& text, const std::string& fileName, const std::filesystem::path& path,
                            const DictionaryReadOptions& opts);
    /// Splits text into tokens (comments dropped); errors name fileName and the line.
    static std::vector<Token> lex(const std::string& text, const std::string& fileName);
};
using DictImpl = DictionaryParser::Impl;

/// A file name as the user would write it in messages: "./system/./controlDict" reads
/// "system/controlDict" (".." segments stay).
std::string displayName(const std::string& given);

/// keyword as a scoped name below d ("solver.tolerance"), for messages.
std::string scopedKeyword(const DictImpl& d, const std::string& keyword);

/// Sets the parent links of a dictionary's direct children to itself (after copies and moves).
void relinkChildren(DictImpl& impl);

/// Whether number text is an integer: digits after an optional sign.
bool isIntegerText(const std::string& s);
/// Text of one token as OpenFOAM writes it (numbers in its default precision of 6).
std::string tokenToText(const Token& t);
/// Tokens joined by single spaces.
std::string tokensToText(const std::vector<Token>& tokens);
/// A dictionary's contents as tokens' text "a 1; b { c 2; }" (no braces around it).
std::string dictContentsText(const DictImpl& impl);

} // namespace pcisph
