// VtkMessageCapture: one output window for the process, each thread's messages kept by its
// own capture.
#include "io/VtkMessageCapture.hpp"

#include <mutex>
#include <sstream>

#include <vtkLogger.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkSmartPointer.h>

namespace pcisph::io {

namespace {

/// The errors VTK reports on this thread while a VtkMessageCapture of it lives (null: none).
thread_local std::string* capturedErrors = nullptr;

/// An output window that keeps VTK's messages instead of printing them: a reader or writer
/// failure becomes one error of ours, not a screen of VTK text followed by it. One window
/// serves every thread: each thread's messages go to its own capture, so that several
/// files are written at once (TimeWriter); a thread without a capture gets the window
/// that was there before. (The window's message type is one member for all threads, so the
/// kinds of message are told apart by the call, not by it.)
class CapturingOutputWindow : public vtkOutputWindow
{
public:
    static CapturingOutputWindow* New();
    vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow);

    vtkOutputWindow* previous = nullptr;

    void DisplayErrorText(const char* text) override
    {
        if (!text) return;
        if (capturedErrors) *capturedErrors += text;
        else if (previous) previous->DisplayErrorText(text);
    }
    // Warnings and other text: dropped while captured (a file VTK merely warns about is fine).
    void DisplayText(const char* text) override { forward(text, &vtkOutputWindow::DisplayText); }
    void DisplayWarningText(const char* text) override { forward(text, &vtkOutputWindow::DisplayWarningText); }
    void DisplayGenericWarningText(const char* text) override
    {
        forward(text, &vtkOutputWindow::DisplayGenericWarningText);
    }
    void DisplayDebugText(const char* text) override { forward(text, &vtkOutputWindow::DisplayDebugText); }

private:
    void forward(const char* text, void (vtkOutputWindow::*display)(const char*))
    {
        if (text && !capturedErrors && previous) (previous->*display)(text);
    }
};
vtkStandardNewMacro(CapturingOutputWindow);

/// The shared window and what it replaced, while any capture lives.
struct State
{
    int captures = 0;
    vtkOutputWindow* previous = nullptr;
    vtkSmartPointer<CapturingOutputWindow> window;
    vtkLogger::Verbosity stderrVerbosity = vtkLogger::VERBOSITY_OFF;
};
std::mutex& captureMutex()
{
    static std::mutex m;
    return m;
}
State& captureState()
{
    static State s;
    return s;
}

} // namespace

VtkMessageCapture::VtkMessageCapture() : outer_(capturedErrors)
{
    {
        std::lock_guard<std::mutex> lock(captureMutex());
        State& s = captureState();
        if (s.captures++ == 0) {
            s.previous = vtkOutputWindow::GetInstance();
            s.previous->Register(nullptr); // SetInstance releases the window it replaces
            s.window = vtkSmartPointer<CapturingOutputWindow>::New();
            s.window->previous = s.previous;
            vtkOutputWindow::SetInstance(s.window);
            s.stderrVerbosity = vtkLogger::GetCurrentVerbosityCutoff();
            vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
        }
    }
    capturedErrors = &errors_;
}

VtkMessageCapture::~VtkMessageCapture()
{
    capturedErrors = outer_;
    std::lock_guard<std::mutex> lock(captureMutex());
    State& s = captureState();
    if (--s.captures == 0) {
        vtkLogger::SetStderrVerbosity(s.stderrVerbosity);
        vtkOutputWindow::SetInstance(s.previous);
        s.previous->UnRegister(nullptr);
        s.previous = nullptr;
        s.window = nullptr;
    }
}

std::string VtkMessageCapture::messages() const
{
    std::istringstream in(errors_);
    std::string line, all;
    while (std::getline(in, line)) {
        // VTK's format: "ERROR: In .../vtkXMLReader.cxx, line 123\nvtkXML...(0x..): text"
        const auto colon = line.find("): ");
        if (line.rfind("vtk", 0) != 0 || colon == std::string::npos) continue;
        if (line.find("vtkExecutive") != std::string::npos ||
            line.find("vtkCompositeDataPipeline") != std::string::npos ||
            line.find("vtkStreamingDemandDrivenPipeline") != std::string::npos)
            continue;
        if (!all.empty()) all += "; ";
        all += line.substr(colon + 3);
    }
    return all;
}

} // namespace pcisph::io
