// Dictionary: OpenFOAM-syntax dictionaries (FoamFile header, comments, nested dictionaries,
// lists, $macros, #include directives, dimensioned values) with typed look-ups that name
// the file and line of every error.
//
// This header is the public interface used by every library and application; the parser
// behind it lives in this folder.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/Vec3.hpp"
#include "core/error/InputError.hpp"

namespace pcisph {

class DictionaryEntry; // one keyword and its value: a sub-dictionary or a token stream

/// Options for reading a file.
struct DictionaryReadOptions
{
    /// Directories searched by #includeEtc, in order (default: $PCISPH_ETC, the project's
    /// etc/ folder, then OpenFOAM's: $FOAM_ETC, else $WM_PROJECT_DIR/etc, when set).
    std::vector<std::filesystem::path> etcDirs;
    /// Expand $macros and #include directives (true), or keep them verbatim (false, for
    /// sphDictionary edits that must keep the file as written).
    bool expand = true;
    /// The case directory that <case>, <system>, <constant> and $FOAM_CASE name, and whose
    /// system/ #includeFunc searches first (default: the nearest folder above the file that
    /// holds a system/ folder, else the file's grandparent folder).
    std::filesystem::path caseDir;
};

class Dictionary
{
public:
    Dictionary();
    ~Dictionary();
    Dictionary(const Dictionary&);
    Dictionary& operator=(const Dictionary&);
    Dictionary(Dictionary&&) noexcept;
    Dictionary& operator=(Dictionary&&) noexcept;

    /// Reads and expands a dictionary file. A missing or malformed file throws InputError.
    static Dictionary read(const std::filesystem::path& file, const DictionaryReadOptions& = {});
    /// Parses text; fileName is used in messages.
    static Dictionary parse(const std::string& text, const std::string& fileName = "<string>",
                            const DictionaryReadOptions& = {});

    /// The file this dictionary (or its parent) was read from, as given.
    const std::string& fileName() const;
    /// The line of the opening of this dictionary (0 for a top level).
    int line() const;
    /// The scoped name of this dictionary in its file, e.g. "functions.probes1" ("" at top).
    std::string scopedName() const;

    // ---- structure ---------------------------------------------------------------------
    /// Keywords in file order (the FoamFile header is not listed).
    std::vector<std::string> keywords() const;
    /// Whether the keyword is present (plain keywords only; regex keys match too).
    bool found(const std::string& keyword) const;
    /// Whether the keyword is a sub-dictionary.
    bool isDict(const std::string& keyword) const;
    /// The sub-dictionary; throws InputError naming the file and line if missing or not a
    /// dictionary.
    const Dictionary& subDict(const std::string& keyword) const;
    /// Line of the keyword (0 if absent).
    int lineOf(const std::string& keyword) const;
    /// Resolves a scoped name ("a.b.c", "$..b"-style not needed here) to an entry's text.
    bool foundScoped(const std::string& scopedKeyword) const;

    // ---- typed values ------------------------------------------------------------------
    /// The value of a keyword as T. Supported T: bool (yes/no/on/off/true/false),
    /// int, long, double, std::string (a word or a quoted string), Vec3 "(x y z)",
    /// std::vector<double>, std::vector<int>, std::vector<std::string>, std::vector<Vec3>.
    /// For double, a dimensioned value "[1 -3 0 0 0 0 0] 1000" or "rho0 [..] 1000" gives
    /// 1000. Missing keyword or wrong type: InputError naming file, line and what was
    /// expected.
    template <class T> T get(const std::string& keyword) const;
    /// The value, or the default when the keyword is absent (a present but malformed value
    /// still throws).
    template <class T> T getOrDefault(const std::string& keyword, const T& deflt) const;
    /// A number that must lie in [lo, hi].
    template <class T> T getInRange(const std::string& keyword, T lo, T hi) const;
    template <class T> T getInRangeOrDefault(const std::string& keyword, T lo, T hi, const T& deflt) const;
    /// A word that must be one of `allowed` ("writeControl sometimes;" is an error that lists
    /// the allowed words).
    std::string getWord(const std::string& keyword, const std::vector<std::string>& allowed) const;
    std::string getWordOrDefault(const std::string& keyword, const std::vector<std::string>& allowed,
                                 const std::string& deflt) const;
    /// The expanded value as text, tokens separated by single spaces (as foamDictionary
    /// -value prints it).
    std::string valueText(const std::string& keyword) const;

    // ---- checks ------------------------------------------------------------------------
    /// Every keyword must be one of `known` (sub-dictionaries too); the first that is not
    /// throws "unknown keyword 'endtime' in system/controlDict line 21; did you mean
    /// 'endTime'?".
    void checkKeywords(const std::vector<std::string>& known) const;
    /// Throws InputError at the keyword's line (the dictionary's line if absent).
    [[noreturn]] void error(const std::string& keyword, const std::string& message) const;

    // ---- editing (for programs that build dictionaries, e.g. tests) ---------------------
    void set(const std::string& keyword, const std::string& valueText);
    void remove(const std::string& keyword);

    /// The files read through #include, #includeEtc and #includeFunc, in reading order, named
    /// as in messages (top-level dictionaries only; empty for sub-dictionaries).
    std::vector<std::string> includedFiles() const;

    /// Writes the expanded dictionary in OpenFOAM syntax (as foamDictionary -expand).
    std::string toString() const;

private:
    friend class DictionaryParser;
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

} // namespace pcisph
