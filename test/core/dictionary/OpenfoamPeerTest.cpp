// Peer test: every dictionary of OpenFOAM's own tutorials parses, and a deterministic sample of
// expanded values equals what OpenFOAM's foamDictionary prints for them.
//
// Which files are dictionaries (the rule): every regular file under the tutorials folder that
// is not compressed (.gz), whose first token (after comments) is a FoamFile header, whose header
// says format ascii (binary files hold raw bytes), and whose body is keyword entries: files
// whose body starts with a number or '(' are bare lists (polyMesh points/faces/owner/boundary,
// cellZones ...), not dictionaries. Fragments without a header are read through the files that
// #include them.
//
// Justified exceptions, each counted apart (any other failure fails the test):
// - files that use #calc, #codeStream, #eval or #if/#ifeq fail with "unsupported directive
//   '#...'": pcisphFoam rejects code in dictionaries by design;
// - files that #include a file the Debian package ships only compressed (name.gz): OpenFOAM
//   opens name.gz in place of name, our reader does not decompress;
// - files that OpenFOAM's own foamDictionary rejects as well (fragments meant to be included
//   elsewhere, the deliberately broken IO/dictionary/fatal-* files).
//
// The sample: from each parsed file one primitive entry written in the file itself with
// plain-word scoped names (no verbatim code), chosen by a hash of its name; then 200 of those
// files by a hash of file and entry (PCISPH_PEER_SAMPLES changes the count). Values are
// compared after collapsing whitespace; foamDictionary runs in the file's case folder.
#define BOOST_TEST_MODULE core_OpenfoamPeer
#define BOOST_TEST_NO_MAIN
#include <boost/test/unit_test.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "core/dictionary/DictionaryData.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

const fs::path tutorials = "/usr/share/doc/openfoam-examples/examples";
const fs::path foamDir = "/usr/share/openfoam";
const char* const codeDirectives[] = {"#calc", "#codeStream", "#eval", "#if", "#ifeq", "#else", "#endif", "#neg"};

std::string foamDictionaryPath()
{
    for (const char* p : {"/usr/bin/foamDictionary", "/usr/lib/openfoam/openfoam1912/bin/foamDictionary"})
        if (fs::exists(p)) return p;
    return "";
}

std::string readFile(const fs::path& p)
{
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string shellQuote(const std::string& s)
{
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string normalise(const std::string& s)
{
    std::string out;
    bool space = false;
    for (char c : s) {
        if (std::isspace(static_cast<unsigned char>(c))) {
            space = !out.empty();
            continue;
        }
        if (space) out += ' ';
        space = false;
        out += c;
    }
    return out;
}

std::uint64_t fnv1a(const std::string& s)
{
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    return h;
}

enum class Kind { NotDictionary, Binary, Dictionary };

// Applies the rule above on the file's tokens.
Kind classify(const fs::path& p, std::string& text)
{
    if (p.extension() == ".gz") return Kind::NotDictionary;
    text = readFile(p);
    if (text.find("FoamFile") == std::string::npos) return Kind::NotDictionary;
    if (std::regex_search(text.substr(0, 3000), std::regex("format\\s+binary\\s*;"))) return Kind::Binary;
    std::vector<Token> toks;
    try {
        toks = DictionaryParser::lex(text, p.string());
    } catch (const InputError&) {
        return Kind::Dictionary; // has a header but does not even lex: report it as a failure
    }
    if (toks.size() < 2 || toks[0].text != "FoamFile" || !toks[1].isPunct('{')) return Kind::NotDictionary;
    std::size_t k = 2;
    for (int depth = 1; k < toks.size() && depth > 0; ++k) {
        if (toks[k].isPunct('{')) ++depth;
        if (toks[k].isPunct('}')) --depth;
    }
    if (k < toks.size() && (toks[k].kind == TokenKind::Number || toks[k].isPunct('('))) return Kind::NotDictionary;
    return Kind::Dictionary;
}

struct Candidate
{
    fs::path file;
    std::string entry; // scoped with '/'
    std::string value;
};

// Entries of the main file with plain-word names whose value is a short token stream.
void collect(const DictImpl& d, const std::string& prefix, const fs::path& file, std::vector<Candidate>& out)
{
    static const std::regex plain("[A-Za-z][A-Za-z0-9_]*");
    for (const auto& e : d.entries) {
        if (prefix.empty() && e.keyword == "FoamFile") continue;
        if (!std::regex_match(e.keyword, plain) || !e.span.valid) continue;
        const std::string name = prefix.empty() ? e.keyword : prefix + "/" + e.keyword;
        if (e.isDict) {
            collect(DictionaryParser::impl(*e.dict), name, file, out);
            continue;
        }
        if (e.tokens.empty() || e.tokens.size() > 40) continue;
        // Verbatim code is printed by foamDictionary as a string: not a value to compare.
        if (std::any_of(e.tokens.begin(), e.tokens.end(), [](const Token& t) { return t.kind == TokenKind::Verbatim; }))
            continue;
        out.push_back({file, name, tokensToText(e.tokens)});
    }
}

// The case folder, found as our reader finds it (the nearest folder above holding system/);
// foamDictionary runs there so that <case> and $FOAM_CASE mean the same to both.
fs::path caseDirOf(const fs::path& file)
{
    fs::path p = file.parent_path();
    for (int k = 0; k < 4 && !p.empty(); ++k, p = p.parent_path())
        if (fs::is_directory(p / "system")) return p;
    return file.parent_path().parent_path();
}

// foamDictionary ARGS FILE, run in the file's case folder.
std::string foamDictionaryCommand(const fs::path& file, const std::string& args)
{
    const fs::path caseDir = caseDirOf(file);
    return "cd " + shellQuote(caseDir.string()) + " && WM_PROJECT_DIR=" + foamDir.string() + " " +
           foamDictionaryPath() + " " + args + " " +
           shellQuote("./" + file.lexically_relative(caseDir).string()); // ./ guards names like -180/U
}

// Whether OpenFOAM's foamDictionary reads the file without a fatal error.
bool foamDictionaryReads(const fs::path& file)
{
    const std::string cmd = foamDictionaryCommand(file, "-keywords") + " >/dev/null 2>&1";
    return std::system(cmd.c_str()) == 0;
}

int sampleSize()
{
    const char* s = std::getenv("PCISPH_PEER_SAMPLES");
    return s ? std::atoi(s) : 200;
}

} // namespace

BOOST_AUTO_TEST_CASE(tutorialsParseAndAgree)
{
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<fs::path> files;
    for (const auto& it : fs::recursive_directory_iterator(tutorials))
        if (it.is_regular_file()) files.push_back(it.path());
    std::sort(files.begin(), files.end());

    DictionaryReadOptions opts;
    opts.etcDirs = {foamDir / "etc"};
    int dictionaries = 0, parsed = 0, rejectedByDesign = 0, binary = 0, gzOnly = 0, invalidInOpenFOAM = 0;
    std::vector<std::string> failures;
    std::vector<Candidate> candidates;
    for (const auto& f : files) {
        std::string text;
        const Kind kind = classify(f, text);
        if (kind == Kind::Binary) ++binary;
        if (kind != Kind::Dictionary) continue;
        ++dictionaries;
        const bool usesCode = std::any_of(std::begin(codeDirectives), std::end(codeDirectives),
                                          [&](const char* d) { return text.find(d) != std::string::npos; });
        try {
            const Dictionary d = DictionaryParser::parse(text, f.string(), f, opts);
            ++parsed;
            std::vector<Candidate> mine;
            collect(DictionaryParser::impl(d), "", f, mine);
            if (!mine.empty()) {
                // One entry per file, chosen by a hash of its name: spread and reproducible.
                std::sort(mine.begin(), mine.end(),
                          [](const Candidate& a, const Candidate& b) { return fnv1a(a.entry) < fnv1a(b.entry); });
                candidates.push_back(mine.front());
            }
        } catch (const InputError& e) {
            const std::string msg = e.what();
            if (usesCode && msg.find("unsupported directive '#") != std::string::npos) {
                ++rejectedByDesign;
                continue;
            }
            const std::size_t hint = msg.find("no such file: ");
            if (hint != std::string::npos && fs::exists(msg.substr(hint + 14) + ".gz")) {
                ++gzOnly; // OpenFOAM reads file.gz in place of a missing file; we do not decompress
                continue;
            }
            if (!foamDictionaryReads(f)) {
                ++invalidInOpenFOAM; // a fragment or negative test that OpenFOAM rejects as well
                BOOST_TEST_MESSAGE("rejected by OpenFOAM too: " << msg);
                continue;
            }
            failures.push_back(msg);
        }
    }
    for (const auto& m : failures) BOOST_ERROR("does not parse: " << m);

    std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
        return fnv1a(a.file.string() + a.entry) < fnv1a(b.file.string() + b.entry);
    });
    if (static_cast<int>(candidates.size()) > sampleSize()) candidates.resize(sampleSize());

    int agree = 0;
    for (const auto& c : candidates) {
        const std::string cmd = foamDictionaryCommand(c.file, "-entry " + shellQuote(c.entry) + " -value") +
                                " 2>/dev/null";
        std::string out;
        if (FILE* p = ::popen(cmd.c_str(), "r")) {
            std::array<char, 4096> buf;
            std::size_t n;
            while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
            ::pclose(p);
        }
        if (normalise(out) == normalise(c.value)) ++agree;
        else
            BOOST_ERROR("value differs: " << c.file.string() << " " << c.entry << ": ours '" << c.value
                                          << "', foamDictionary '" << normalise(out) << "'");
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "parsed " << parsed << " of " << dictionaries << " files; values agree " << agree << " of "
              << candidates.size() << "\n"
              << "(" << dictionaries << " dictionaries found, " << rejectedByDesign
              << " rejected by design for #calc/#codeStream/#eval/#if, " << gzOnly
              << " that include a file shipped only as .gz, " << invalidInOpenFOAM
              << " that OpenFOAM's foamDictionary rejects too; " << binary << " binary files skipped; " << seconds
              << " s)\n";
    BOOST_TEST(parsed == dictionaries - rejectedByDesign - gzOnly - invalidInOpenFOAM);
    BOOST_TEST(agree == static_cast<int>(candidates.size()));
    BOOST_TEST(candidates.size() >= 100u);
}

int main(int argc, char* argv[])
{
    if (!fs::is_directory(tutorials) || foamDictionaryPath().empty()) {
        std::cout << "skipped: needs the Debian packages openfoam and openfoam-examples\n";
        return 77;
    }
    return boost::unit_test::unit_test_main([] { return true; }, argc, argv);
}
