// DictionaryExercise: what the dictionary fuzz targets do with a dictionary that parsed:
// every typed look-up on every keyword, sub-dictionaries, copies, edits and toString.
// Only pcisph::InputError may come out of a look-up; anything else escapes and is a finding.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "core/dictionary/Dictionary.hpp"

namespace pcisph::fuzz {

/// Calls fn and swallows an InputError (the clear error a bad value must give).
template <class Fn> void expectInputErrorOnly(Fn&& fn)
{
    try {
        fn();
    } catch (const InputError& e) {
        // The message must be usable: what() is a non-empty text.
        if (e.what()[0] == '\0') {
            std::fprintf(stderr, "InputError with an empty message\n");
            std::abort();
        }
    }
}

template <class T> void tryGet(const Dictionary& d, const std::string& keyword)
{
    expectInputErrorOnly([&] { (void)d.get<T>(keyword); });
}

constexpr std::size_t lookUps = 15;

/// Typed look-up number `pick` (0 to lookUps - 1) of keyword k.
inline void lookUp(const Dictionary& d, const std::string& k, std::size_t pick)
{
    switch (pick) {
    case 0: tryGet<bool>(d, k); break;
    case 1: tryGet<int>(d, k); break;
    case 2: tryGet<long>(d, k); break;
    case 3: tryGet<double>(d, k); break;
    case 4: tryGet<std::string>(d, k); break;
    case 5: tryGet<Vec3>(d, k); break;
    case 6: tryGet<std::vector<double>>(d, k); break;
    case 7: tryGet<std::vector<int>>(d, k); break;
    case 8: tryGet<std::vector<std::string>>(d, k); break;
    case 9: tryGet<std::vector<Vec3>>(d, k); break;
    case 10: expectInputErrorOnly([&] { (void)d.getInRange<double>(k, 0.0, 1.0); }); break;
    case 11: expectInputErrorOnly([&] { (void)d.getInRange<int>(k, -3, 3); }); break;
    case 12: expectInputErrorOnly([&] { (void)d.getWord(k, {"endTime", "writeNow", "yes"}); }); break;
    case 13: expectInputErrorOnly([&] { (void)d.subDict(k); }); break; // not a dictionary
    default: expectInputErrorOnly([&] { (void)d.getOrDefault<double>(k, 0.5); }); break;
    }
}

/// The look-ups of the public interface on the keywords (at most `maxKeys` per level,
/// `maxDepth` levels of sub-dictionaries, so a wide input cannot make one run slow).
inline void exerciseDictionary(const Dictionary& d, int depth = 0)
{
    constexpr int maxDepth = 6;
    constexpr std::size_t maxKeys = 24;
    (void)d.fileName();
    (void)d.line();
    (void)d.scopedName();
    const std::vector<std::string> keys = d.keywords();
    std::size_t count = 0;
    for (const std::string& k : keys) {
        if (++count > maxKeys) break;
        (void)d.found(k);
        (void)d.lineOf(k);
        expectInputErrorOnly([&] { (void)d.foundScoped(k); });
        if (d.isDict(k)) {
            expectInputErrorOnly([&] {
                const Dictionary& sub = d.subDict(k);
                if (depth < maxDepth) exerciseDictionary(sub, depth + 1);
            });
            tryGet<double>(d, k); // a dictionary where a number is expected
            continue;
        }
        // Two of the look-ups per keyword, picked by the keyword, so that a run stays fast
        // (each failed look-up throws) while the corpus as a whole tries them all.
        const std::size_t h = std::hash<std::string>{}(k);
        for (std::size_t pick : {h % lookUps, (h / lookUps) % lookUps}) lookUp(d, k, pick);
        expectInputErrorOnly([&] { (void)d.valueText(k); });
    }
    expectInputErrorOnly([&] { (void)d.get<double>("noSuchKeyword"); });
    expectInputErrorOnly([&] { (void)d.getOrDefault<double>("deltaT", 1e-3); });
    expectInputErrorOnly([&] { (void)d.getInRangeOrDefault<int>("maxIterations", 1, 100, 18); });
    expectInputErrorOnly([&] { (void)d.getWordOrDefault("stopAt", {"endTime", "writeNow"}, "endTime"); });
    expectInputErrorOnly([&] { d.checkKeywords({"FoamFile", "application", "deltaT"}); });
    expectInputErrorOnly([&] { (void)d.foundScoped("a.b.c"); });
    expectInputErrorOnly([&] { (void)d.foundScoped("..a"); });
    expectInputErrorOnly([&] { (void)d.foundScoped(":a.b"); });
}

/// Copies and edits a dictionary, then writes it: the editing interface on fuzzed content.
inline void exerciseEdits(const Dictionary& d)
{
    Dictionary copy = d;
    expectInputErrorOnly([&] { copy.set("fuzzValue", "(1 2 3)"); });
    const std::vector<std::string> keys = copy.keywords();
    if (!keys.empty()) {
        expectInputErrorOnly([&] { copy.set(keys.front(), "1.5"); });
        expectInputErrorOnly([&] { copy.remove(keys.back()); });
    }
    (void)copy.toString();
    Dictionary moved = std::move(copy);
    (void)moved.keywords();
}

/// Whether toString must parse again (PCISPH_FUZZ_ROUNDTRIP=1); off by default, since a
/// written dictionary that does not read back is a finding of another kind than a crash.
inline bool strictRoundTrip()
{
    static const bool strict = [] {
        const char* v = std::getenv("PCISPH_FUZZ_ROUNDTRIP");
        return v && *v == '1';
    }();
    return strict;
}

/// What a target does with a dictionary that parsed.
inline void exerciseParsed(const Dictionary& d, const DictionaryReadOptions& opts)
{
    exerciseDictionary(d);
    exerciseEdits(d);
    const std::string text = d.toString();
    try {
        const Dictionary again = Dictionary::parse(text, "roundTrip", opts);
        (void)again.toString();
    } catch (const InputError& e) {
        if (strictRoundTrip()) {
            std::fprintf(stderr, "toString wrote text that does not parse again: %s\n---\n%s\n---\n", e.what(),
                         text.c_str());
            std::abort();
        }
    }
}

} // namespace pcisph::fuzz
