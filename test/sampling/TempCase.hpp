// TempCase: a fresh case folder (with system/) under the system's temporary folder, removed
// at the end of the test, for the tests of the function objects.
#pragma once

#include <filesystem>
#include <random>
#include <string>

namespace pcisph::test {

struct TempCase
{
    std::filesystem::path dir;
    explicit TempCase(const std::string& prefix = "pcisph-functionObjects-")
    {
        std::random_device rd;
        dir = std::filesystem::temp_directory_path() / (prefix + std::to_string(rd()));
        std::filesystem::create_directories(dir / "system");
    }
    ~TempCase() { std::filesystem::remove_all(dir); }
    TempCase(const TempCase&) = delete;
    TempCase& operator=(const TempCase&) = delete;
    /// postProcessing/<object>/<timeName>/<name>
    std::filesystem::path file(const std::string& name, const std::string& object,
                               const std::string& timeName = "0") const
    {
        return dir / "postProcessing" / object / timeName / name;
    }
};

} // namespace pcisph::test
