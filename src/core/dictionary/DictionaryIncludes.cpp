// #include and its variants' reading of another file into the dictionary, and #includeFunc's
// function objects from system/ or etc/caseDicts with their arguments applied.
#include "core/dictionary/DictionaryReader.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace pcisph::dictionaryReading {

std::string readWholeFile(const fs::path& p, const std::string& shown, int line, const std::string& from)
{
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
        if (from.empty()) throw InputError(shown, 0, "expected a dictionary file, found a directory");
        throw InputError(from, line, "cannot include '" + shown + "': it is a directory");
    }
    if (fs::exists(p, ec) && !fs::is_regular_file(p, ec)) {
        if (from.empty())
            throw InputError(shown, 0, "expected a dictionary file, found a device or other special file");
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

void Parser::include(Source& src, DictImpl& dict, const Token& d, const fs::path& file, const std::string& shownName,
                     bool optional)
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

namespace {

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
    for (auto it = fs::recursive_directory_iterator(dir, ec); it != fs::recursive_directory_iterator();
         it.increment(ec)) {
        if (ec) break;
        if (it->is_regular_file(ec) && it->path().filename() == name) hits.push_back(it->path());
    }
    std::sort(hits.begin(), hits.end());
    return hits.empty() ? fs::path() : hits.front();
}
} // namespace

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
            if (a[k] == '=' && depth == 0) {
                eq = k;
                break;
            }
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

} // namespace pcisph::dictionaryReading
