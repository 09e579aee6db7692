// The errors a run raises that are not the user's input (InputError): a file that cannot
// be written, a device that fails. Typed, so that a layer above tells them apart without
// reading their text.
#pragma once

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace pcisph {

/// A file or folder that could not be written: its path and the system's errno (0 when the
/// failure has none, e.g. a library that reports no code). what() names both.
class WriteError : public std::runtime_error
{
public:
    WriteError(std::filesystem::path path, int errorNumber, const std::string& detail = "")
        : std::runtime_error(describe(path, errorNumber, detail)), path_(std::move(path)), errno_(errorNumber)
    {
    }

    /// The error as another rank of a parallel run reported it: `what` is its what().
    static WriteError relayed(std::filesystem::path path, int errorNumber, const std::string& what)
    {
        return WriteError(Relayed{}, std::move(path), errorNumber, what);
    }

    const std::filesystem::path& path() const noexcept { return path_; }
    /// The system's error number (ENOSPC for a full disk), 0 when unknown.
    int errorNumber() const noexcept { return errno_; }
    bool diskFull() const noexcept { return errno_ == ENOSPC || errno_ == EDQUOT; }

private:
    struct Relayed
    {
    };
    WriteError(Relayed, std::filesystem::path path, int errorNumber, const std::string& what)
        : std::runtime_error(what), path_(std::move(path)), errno_(errorNumber)
    {
    }

    static std::string describe(const std::filesystem::path& path, int e, const std::string& detail)
    {
        std::string s = "cannot write " + path.string();
        if (e != 0) s += ": " + std::string(std::strerror(e));
        if (!detail.empty()) s += (e != 0 ? " (" : ": ") + detail + (e != 0 ? ")" : "");
        return s;
    }

    std::filesystem::path path_;
    int errno_ = 0;
};

/// Thrown on the ranks of a parallel run other than the one that reports an error all the
/// ranks know of (rank 0, or the rank that found it in the input): they end quietly with
/// exit code 1.
class ErrorOnAnotherRank : public std::runtime_error
{
public:
    ErrorOnAnotherRank() : std::runtime_error("an error on another rank") {}
};

/// An error that every rank of a parallel run has agreed on and stops on together (a write
/// that failed on one of them): rank 0 reports it, the others throw ErrorOnAnotherRank, and
/// since no rank waits on another, none needs to be ended.
class ErrorOnEveryRank : public std::runtime_error
{
public:
    using std::runtime_error::runtime_error;
};

/// A failure of the backend's device (a kernel fault, an allocation that fails) in a named
/// phase of a step. what() names the phase.
class DeviceError : public std::runtime_error
{
public:
    DeviceError(std::string phase, const std::string& what)
        : std::runtime_error("in the '" + phase + "' phase: " + what), phase_(std::move(phase))
    {
    }
    const std::string& phase() const noexcept { return phase_; }

private:
    std::string phase_;
};

} // namespace pcisph
