// The lexer of OpenFOAM's dictionary syntax: text to tokens, one at a time (internal to the
// dictionary library).
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "core/dictionary/DictionaryData.hpp"

namespace pcisph::dictionaryReading {

/// White space as OpenFOAM's tokeniser skips it.
bool isSpace(char c);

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

} // namespace pcisph::dictionaryReading
