// DictionaryEditor: edits one entry of a dictionary file in place (as sphDictionary -set, -add,
// -remove do), keeping every other byte of the file (comments, layout) as it was.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/dictionary/Dictionary.hpp"

namespace pcisph {

class DictionaryEditor
{
public:
    /// Reads a file for editing. A missing or malformed file throws InputError.
    static DictionaryEditor read(const std::filesystem::path& file, const DictionaryReadOptions& = {});
    /// Edits text; fileName is used in messages, path (may be empty) for checking #includes.
    DictionaryEditor(std::string text, std::string fileName, std::filesystem::path path = {},
                     DictionaryReadOptions opts = {});

    /// Sets the value of a scoped entry ("a.b.c" or "a/b/c") to valueText (OpenFOAM syntax:
    /// "0.5", "(0 0 1)", "{ type fixed; }"). A missing entry is added at the end of its
    /// dictionary, with any missing parent dictionaries. Throws InputError (text unchanged) if
    /// the edited text would not read.
    void set(const std::string& scopedKeyword, const std::string& valueText);
    /// Removes a scoped entry with its line; throws InputError if there is none.
    void remove(const std::string& scopedKeyword);
    /// Whether the file itself (not an #include) holds the scoped entry.
    bool holds(const std::string& scopedKeyword) const;

    const std::string& text() const { return text_; }
    /// Writes the text to file through a temporary file and a rename, so the file is either
    /// the old one or the new one, never half written.
    void write(const std::filesystem::path& file) const;

private:
    void check(const std::string& newText, const std::string& what) const;

    std::string text_;
    std::string fileName_;
    std::filesystem::path path_;
    DictionaryReadOptions opts_;
};

/// Splits "a.b.c" or "a/b/c" into its keywords.
std::vector<std::string> splitScopedName(const std::string& scopedKeyword);

/// The entry as foamDictionary prints it: "keyword value;" or a dictionary block; with
/// valueOnly just the value. Throws InputError naming the file if there is no such entry.
std::string entryToText(const Dictionary& dict, const std::string& scopedKeyword, bool valueOnly);
/// The keywords of the scoped sub-dictionary ("" for the top level, the FoamFile header included
/// as foamDictionary lists it).
std::vector<std::string> entryKeywords(const Dictionary& dict, const std::string& scopedKeyword);

/// Writes text to file through a temporary file in the same folder and a rename.
void writeFileAtomically(const std::filesystem::path& file, const std::string& text);

} // namespace pcisph
