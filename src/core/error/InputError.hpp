// InputError: the one kind of error a user's input raises, naming the file and the line.
#pragma once

#include <stdexcept>
#include <string>

namespace pcisph {

/// Bad input: a malformed or missing file, a wrong value. Every application catches it in
/// main, prints what() once and exits non-zero, before anything is written.
class InputError : public std::runtime_error
{
public:
    /// what() reads "<message> in <file> line <line>[; <hint>]"; line 0 leaves the line out,
    /// an empty file leaves " in ..." out.
    InputError(std::string file, int line, std::string message, std::string hint = "");
    /// An error with no file to name (a command-line option, say).
    explicit InputError(std::string message);

    const std::string& file() const noexcept { return file_; }
    int line() const noexcept { return line_; }
    const std::string& message() const noexcept { return message_; }

private:
    std::string file_;
    int line_ = 0;
    std::string message_;
};

} // namespace pcisph
