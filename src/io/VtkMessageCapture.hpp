// VtkMessageCapture: VTK's error messages on this thread kept for our own error instead of
// printed, while a capture lives.
#pragma once

#include <string>

namespace pcisph::io {

/// Routes this thread's VTK messages to itself for its lifetime. The first capture of the
/// process installs a shared output window (and turns off vtkLogger's copies of errors on
/// stderr); the last one puts back what was there. The lock is held only for that, not
/// while VTK reads or writes. A writer failure becomes one error of ours, not a screen of
/// VTK text followed by it; several files may be written at once, each thread's messages
/// going to its own capture.
class VtkMessageCapture
{
public:
    VtkMessageCapture();
    ~VtkMessageCapture();
    VtkMessageCapture(const VtkMessageCapture&) = delete;
    VtkMessageCapture& operator=(const VtkMessageCapture&) = delete;

    /// What VTK said, without its "ERROR: In file, line" preambles and the pipeline's
    /// request dumps: "Error opening output file ...; Error code "Is a directory"".
    std::string messages() const;
    bool anyError() const { return !errors_.empty(); }

private:
    std::string errors_;
    std::string* outer_; // a capture further out on this thread, restored after this one
};

} // namespace pcisph::io
