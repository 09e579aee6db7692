// sphDictionary: queries and edits dictionary files like OpenFOAM's foamDictionary; an edit
// rewrites only the entry it touches and replaces the file atomically.
//
// Usage: sphDictionary FILE [-entry NAME] [-value] [-keywords] [-expand] [-includes]
//                           [-set VALUE] [-add VALUE] [-remove] [-disableFunctionEntries]
#include <iostream>

#include "core/args/ArgList.hpp"
#include "core/dictionary/Dictionary.hpp"
#include "core/dictionary/DictionaryEditor.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace {

const char* const usage = R"(Examples:
  sphDictionary system/controlDict -entry endTime -value
      prints 2
  sphDictionary system/sphSolution -entry PCISPH.maxIterations        (or PCISPH/maxIterations)
      prints  maxIterations   18;
  sphDictionary system/controlDict -keywords
  sphDictionary system/controlDict -entry functions -keywords
  sphDictionary system/controlDict -expand        the file with $macros and #includes expanded
  sphDictionary system/controlDict -includes      the files it #includes
  sphDictionary system/controlDict -entry endTime -set 0.5
  sphDictionary system/controlDict -set "endTime=0.5"
  sphDictionary system/sphSolution -set "PCISPH.maxDensityError=0.005"
  sphDictionary system/controlDict -entry functions.probes1 -add "{ type probes; fields (p); }"
  sphDictionary system/controlDict -entry writeFormat -remove
An edit changes only the entry it names (comments and layout elsewhere stay as they were),
adds a missing entry at the end of its dictionary, and writes the file through a temporary
file and a rename; an edit that would leave a dictionary that does not read changes nothing.
FILE is relative to the current folder, or to -case DIR when given.)";

int run(int argc, char** argv)
{
    ArgList args("sphDictionary", "Interrogates and edits dictionary files, like OpenFOAM's foamDictionary", usage);
    args.addArgument("FILE", "the dictionary file");
    args.addOption("entry", "NAME", "the entry to report or edit; scoped as a.b.c or a/b/c");
    args.addBoolOption("value", "print the value of the entry only");
    args.addBoolOption("keywords", "list the keywords of the file or of the entry's dictionary");
    args.addBoolOption("expand", "print the dictionary with $macros and #include directives expanded");
    args.addBoolOption("includes", "list the files read through #include directives");
    args.addOption("set", "VALUE", "set the entry's value (\"a.b=value\" without -entry), adding it if absent");
    args.addOption("add", "VALUE", "add the entry (\"a.b=value\" without -entry); a dictionary value merges");
    args.addBoolOption("remove", "remove the entry");
    args.addBoolOption("disableFunctionEntries", "report the file as written: no $macro or #include expansion");
    if (!args.parse(argc, argv)) return 0;

    fs::path file = args.arguments()[0];
    if (file.is_relative() && args.found("case")) file = args.caseDir() / file;

    const bool editSet = args.found("set"), editAdd = args.found("add"), editRemove = args.found("remove");
    if (int(editSet) + int(editAdd) + int(editRemove) > 1)
        throw InputError("sphDictionary: give only one of -set, -add and -remove");

    if (editSet || editAdd || editRemove) {
        std::string entry = args.getOrDefault("entry", "");
        std::string value;
        if (editRemove) {
            if (entry.empty()) throw InputError("sphDictionary: -remove needs -entry NAME");
        } else {
            value = args.get(editSet ? "set" : "add");
            if (entry.empty()) {
                const auto eq = value.find('=');
                if (eq == std::string::npos)
                    throw InputError("sphDictionary: -" + std::string(editSet ? "set" : "add") +
                                     " needs -entry NAME or the form \"NAME=value\"");
                entry = value.substr(0, eq);
                value = value.substr(eq + 1);
            }
        }
        DictionaryEditor ed = DictionaryEditor::read(file);
        if (editRemove) {
            ed.remove(entry);
        } else if (editAdd && ed.holds(entry) && !value.empty() && value.find('{') != std::string::npos &&
                   Dictionary::read(file).foundScoped(entry)) {
            // -add of a dictionary into an existing one merges entry by entry, as OpenFOAM does.
            const Dictionary parsed = Dictionary::parse("x " + value + ";", "-add");
            if (parsed.isDict("x")) {
                const Dictionary& add = parsed.subDict("x");
                for (const auto& k : add.keywords())
                    ed.set(entry + (entry.find('/') != std::string::npos ? "/" : ".") + k, add.valueText(k));
            } else {
                ed.set(entry, value);
            }
        } else {
            ed.set(entry, value);
        }
        ed.write(file);
        return 0;
    }

    DictionaryReadOptions opts;
    opts.expand = !args.found("disableFunctionEntries");
    const Dictionary dict = Dictionary::read(file, opts);
    if (args.found("includes")) {
        for (const auto& f : dict.includedFiles()) std::cout << f << '\n';
        return 0;
    }
    const std::string entry = args.getOrDefault("entry", "");
    if (args.found("keywords")) {
        for (const auto& k : entryKeywords(dict, entry)) std::cout << k << '\n';
        return 0;
    }
    if (!entry.empty()) {
        std::cout << entryToText(dict, entry, args.found("value"));
        return 0;
    }
    std::cout << dict.toString();
    return 0;
}

} // namespace

int main(int argc, char** argv)
{
    return runApplication("sphDictionary", [&] { return run(argc, argv); });
}
