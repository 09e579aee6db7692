#include "core/error/InputError.hpp"

namespace pcisph {

namespace {
std::string compose(const std::string& file, int line, const std::string& message, const std::string& hint)
{
    std::string s = message;
    if (!file.empty()) {
        s += " in " + file;
        if (line > 0) s += " line " + std::to_string(line);
    }
    if (!hint.empty()) s += "; " + hint;
    return s;
}
} // namespace

InputError::InputError(std::string file, int line, std::string message, std::string hint)
    : std::runtime_error(compose(file, line, message, hint)), file_(std::move(file)), line_(line),
      message_(std::move(message))
{
}

InputError::InputError(std::string message) : std::runtime_error(message), message_(std::move(message)) {}

} // namespace pcisph
