// Support for the hostile-input tests: each case runs in a forked child with limits on wall
// time and address space, so that a crash or a runaway allocation fails that case alone, and
// the outcome is checked in the parent.
#pragma once

#include <filesystem>
#include <functional>
#include <string>

namespace pcisph::hostile {

/// How a case ended.
struct Outcome
{
    enum Kind { returned, inputError, otherException, badAlloc, crashed, timedOut } kind = crashed;
    std::string message; ///< what() of the exception, or the signal
    double seconds = 0;  ///< wall time of the child
    long peakRssMb = 0;  ///< the child's peak resident memory
};

std::string describe(const Outcome& o);

/// Runs fn in a forked child limited to `seconds` of wall time and `memoryMb` of address space.
Outcome isolated(const std::function<void()>& fn, int seconds = 30, long memoryMb = 3072);

/// The case must end in an InputError whose message names `file`.
void requireInputErrorNaming(const Outcome& o, const std::string& file);

/// A small file must not make the reader touch much memory (the address-space limit turns
/// a huge allocation into std::bad_alloc; this catches the large ones that succeed).
void requireBoundedMemory(const Outcome& o, long limitMb);

/// The case must end normally or in an InputError naming `file` (input that may be valid).
void requireNoFailure(const Outcome& o, const std::string& file);

/// A fresh, empty folder below the build tree for one test.
std::filesystem::path scratch(const std::string& name);

/// Writes text to file (creating its folder) and returns file.
std::filesystem::path writeText(const std::filesystem::path& file, const std::string& text);

} // namespace pcisph::hostile
