// Particle files: particles.vtu through VTK's XML UnstructuredGrid writer (one VTK_VERTEX per
// particle, appended raw binary, zlib) and the particles.vtu.series JSON.
//
// The reader is our own, not VTK's vtkXMLUnstructuredGridReader: VTK's XML reader crashes on
// corrupted input (segmentation faults in vtkXMLReader::ReadXMLInformation, a floating-point
// exception, multi-gigabyte allocations from corrupted block headers) and reads arrays of the
// wrong size or type without complaint. So the reader of our own format is our own: it
// validates the whole file (XML header, every array's block header against the file's length
// and the size the array must have, every zlib block inflating to its stated size) before it
// keeps a value, and any broken file is an InputError. The writer stays VTK's.
#include "io/ParticleFile.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <unistd.h>

#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLogger.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkZLibDataCompressor.h>
#include <zlib.h>

#include "core/error/InputError.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

// ---- VTK's messages -----------------------------------------------------------------------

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

/// Routes this thread's VTK messages to itself for its lifetime. The first capture of the
/// process installs the shared window (and turns off vtkLogger's copies of errors on
/// stderr); the last one puts back what was there. The lock is held only for that, not
/// while VTK reads or writes.
class VtkMessageCapture
{
public:
    VtkMessageCapture() : outer_(capturedErrors)
    {
        {
            std::lock_guard<std::mutex> lock(mutex());
            State& s = state();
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
    ~VtkMessageCapture()
    {
        capturedErrors = outer_;
        std::lock_guard<std::mutex> lock(mutex());
        State& s = state();
        if (--s.captures == 0) {
            vtkLogger::SetStderrVerbosity(s.stderrVerbosity);
            vtkOutputWindow::SetInstance(s.previous);
            s.previous->UnRegister(nullptr);
            s.previous = nullptr;
            s.window = nullptr;
        }
    }
    VtkMessageCapture(const VtkMessageCapture&) = delete;
    VtkMessageCapture& operator=(const VtkMessageCapture&) = delete;

    /// What VTK said, without its "ERROR: In file, line" preambles and the pipeline's
    /// request dumps: "Error opening output file ...; Error code "Is a directory"".
    std::string messages() const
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
    bool anyError() const { return !errors_.empty(); }

private:
    struct State
    {
        int captures = 0;
        vtkOutputWindow* previous = nullptr;
        vtkSmartPointer<CapturingOutputWindow> window;
        vtkLogger::Verbosity stderrVerbosity = vtkLogger::VERBOSITY_OFF;
    };
    static std::mutex& mutex()
    {
        static std::mutex m;
        return m;
    }
    static State& state()
    {
        static State s;
        return s;
    }
    std::string errors_;
    std::string* outer_; // a capture further out on this thread, restored after this one
};

// ---- atomic replacement -------------------------------------------------------------------

/// A temporary name in the folder of `file` (a rename within one file system is atomic).
/// Hidden, so that listings of the folder never show it.
fs::path temporaryName(const fs::path& file)
{
    return file.parent_path() / ("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
}

/// Creates the folder of `file`; throws std::runtime_error naming it when that fails.
void createParentFolder(const fs::path& file)
{
    const fs::path parent = file.parent_path();
    if (parent.empty()) return;
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent))
        throw std::runtime_error("cannot create folder " + parent.string() + " for " +
                                 file.string() + ": " +
                                 (ec ? ec.message() : std::string("not a directory")));
}

/// Removes a temporary file left by a failed write (never a folder or anything else that
/// happens to carry the name).
void removeTemporary(const fs::path& tmp)
{
    std::error_code ec;
    if (fs::is_regular_file(fs::symlink_status(tmp, ec))) fs::remove(tmp, ec);
}

/// Renames `tmp` onto `file`; on failure removes `tmp` and throws naming `file`.
void replaceFile(const fs::path& tmp, const fs::path& file)
{
    std::error_code ec;
    fs::rename(tmp, file, ec);
    if (ec) {
        removeTemporary(tmp);
        throw std::runtime_error("cannot write " + file.string() + ": " + ec.message());
    }
}

// ---- helpers for reading --------------------------------------------------------------------

[[noreturn]] void fileError(const fs::path& file, const std::string& what)
{
    throw InputError(file.string(), 0, what);
}

/// Text of the file quoted in a message: at most 40 characters, anything unprintable (a NUL
/// above all, which would end what()) shown as '?'.
std::string shown(std::string_view text)
{
    std::string out(text.substr(0, 40));
    for (char& c : out)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    return out;
}

/// The first and the last bytes of a file: enough to tell a VTU from something else and a
/// complete file from a truncated one before VTK sees it.
void checkVtuShape(const fs::path& file)
{
    std::error_code ec;
    if (!fs::exists(file, ec)) fileError(file, "missing particle file (expected a VTK XML UnstructuredGrid .vtu)");
    if (!fs::is_regular_file(file, ec)) fileError(file, "not a regular file (expected a particles.vtu)");
    std::ifstream in(file, std::ios::binary);
    if (!in) fileError(file, "cannot open the particle file");
    const auto size = fs::file_size(file, ec);
    if (ec || size == 0) fileError(file, "empty particle file (expected a VTK XML UnstructuredGrid)");

    std::string head(std::min<std::uintmax_t>(size, 512), '\0');
    in.read(head.data(), std::streamsize(head.size()));
    if (head.find("<VTKFile") == std::string::npos)
        fileError(file, "not a VTK XML file (expected a <VTKFile> element)");
    if (head.find("type=\"UnstructuredGrid\"") == std::string::npos)
        fileError(file, "not a VTK UnstructuredGrid file (expected type=\"UnstructuredGrid\")");

    // A complete file ends with </VTKFile> (and a newline); a cut one does not.
    const std::uintmax_t tailSize = std::min<std::uintmax_t>(size, 64);
    std::string tail(tailSize, '\0');
    in.seekg(std::streamoff(size - tailSize));
    in.read(tail.data(), std::streamsize(tail.size()));
    if (tail.find("</VTKFile>") == std::string::npos)
        fileError(file, "truncated particle file (no closing </VTKFile>)");
}

template <class Array> vtkSmartPointer<Array> wrap(const char* name, const void* data, vtkIdType n, int components)
{
    auto a = vtkSmartPointer<Array>::New();
    a->SetName(name);
    a->SetNumberOfComponents(components);
    // save=1: VTK must not free the particle set's memory; the array only lives during Write().
    a->SetArray(const_cast<typename Array::ValueType*>(
                    static_cast<const typename Array::ValueType*>(data)),
                n * components, 1);
    return a;
}

template <class Array> vtkSmartPointer<Array> scalarField(const char* name, typename Array::ValueType v)
{
    auto a = vtkSmartPointer<Array>::New();
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, v);
    return a;
}

// ---- JSON, for the series file --------------------------------------------------------------

/// The shortest decimal that reads back as exactly `v` (0.05, never 0.050000000000000003).
std::string shortestDecimal(double v)
{
    char buf[40];
    for (int precision = 1; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

std::string jsonQuote(const std::string& s)
{
    std::string out = "\"";
    for (char c : s) {
        switch (c) {
        case '"': out += "\\\""; break;
        case '\\': out += "\\\\"; break;
        case '\n': out += "\\n"; break;
        case '\t': out += "\\t"; break;
        default:
            if (static_cast<unsigned char>(c) < 0x20) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", c);
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out + "\"";
}

/// A small JSON reader: enough for the series files ParaView and we write, with errors that
/// name the file and line.
class JsonReader
{
public:
    JsonReader(std::string text, std::string file) : text_(std::move(text)), file_(std::move(file)) {}

    struct Value
    {
        enum Kind { null, boolean, number, string, array, object } kind = null;
        double num = 0;
        std::string str;
        std::vector<Value> items;                               // array
        std::vector<std::pair<std::string, Value>> members;    // object
        int line = 0;

        const Value* member(const std::string& key) const
        {
            for (const auto& m : members)
                if (m.first == key) return &m.second;
            return nullptr;
        }
    };

    Value document()
    {
        Value v = value();
        skipSpace();
        if (pos_ != text_.size()) error("unexpected text after the JSON document");
        return v;
    }

    [[noreturn]] void error(const std::string& what, int line = 0) const
    {
        throw InputError(file_, line ? line : line_, what);
    }

private:
    void skipSpace()
    {
        while (pos_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[pos_]))) {
            if (text_[pos_] == '\n') ++line_;
            ++pos_;
        }
    }
    char peek()
    {
        skipSpace();
        if (pos_ >= text_.size()) error("unexpected end of the JSON document");
        return text_[pos_];
    }
    void expect(char c)
    {
        if (peek() != c) error(std::string("expected '") + c + "' but found '" + shown(std::string_view(&text_[pos_], 1)) + "'");
        ++pos_;
    }

    /// A series file nests three levels; 64 keeps a hostile file off the end of the stack.
    static constexpr int maxDepth = 64;

    Value value(int depth = 0)
    {
        if (depth > maxDepth) error("JSON nested more than " + std::to_string(maxDepth) + " levels deep");
        Value v;
        const char c = peek();
        v.line = line_;
        if (c == '{') {
            v.kind = Value::object;
            ++pos_;
            if (peek() == '}') { ++pos_; return v; }
            for (;;) {
                if (peek() != '"') error("expected a quoted key in a JSON object");
                std::string key = stringLiteral();
                expect(':');
                v.members.emplace_back(std::move(key), value(depth + 1));
                if (peek() == ',') { ++pos_; continue; }
                expect('}');
                return v;
            }
        }
        if (c == '[') {
            v.kind = Value::array;
            ++pos_;
            if (peek() == ']') { ++pos_; return v; }
            for (;;) {
                v.items.push_back(value(depth + 1));
                if (peek() == ',') { ++pos_; continue; }
                expect(']');
                return v;
            }
        }
        if (c == '"') {
            v.kind = Value::string;
            v.str = stringLiteral();
            return v;
        }
        for (const char* word : {"true", "false", "null"}) {
            if (text_.compare(pos_, std::strlen(word), word) == 0) {
                pos_ += std::strlen(word);
                v.kind = word[0] == 'n' ? Value::null : Value::boolean;
                v.num = word[0] == 't';
                return v;
            }
        }
        const char* begin = text_.c_str() + pos_;
        char* end = nullptr;
        errno = 0;
        v.num = std::strtod(begin, &end);
        if (end == begin || errno == ERANGE) error("expected a JSON value");
        v.kind = Value::number;
        pos_ += std::size_t(end - begin);
        return v;
    }

    std::string stringLiteral()
    {
        expect('"');
        std::string s;
        while (pos_ < text_.size() && text_[pos_] != '"') {
            char c = text_[pos_++];
            if (c == '\n') error("unterminated JSON string");
            if (c == '\\') {
                if (pos_ >= text_.size()) break;
                char e = text_[pos_++];
                switch (e) {
                case 'n': s += '\n'; break;
                case 't': s += '\t'; break;
                case 'r': s += '\r'; break;
                case 'b': s += '\b'; break;
                case 'f': s += '\f'; break;
                case 'u': {
                    if (pos_ + 4 > text_.size()) error("bad \\u escape in a JSON string");
                    unsigned code = 0;
                    for (int k = 0; k < 4; ++k) {
                        const char h = text_[pos_ + std::size_t(k)];
                        const int d = h >= '0' && h <= '9'   ? h - '0'
                                      : h >= 'a' && h <= 'f' ? h - 'a' + 10
                                      : h >= 'A' && h <= 'F' ? h - 'A' + 10
                                                             : -1;
                        if (d < 0) error("bad \\u escape in a JSON string (expected four hex digits)");
                        code = code * 16 + unsigned(d);
                    }
                    pos_ += 4;
                    // UTF-8 of a BMP code point (file names are ASCII in practice).
                    if (code < 0x80) s += char(code);
                    else if (code < 0x800) { s += char(0xC0 | (code >> 6)); s += char(0x80 | (code & 0x3F)); }
                    else { s += char(0xE0 | (code >> 12)); s += char(0x80 | ((code >> 6) & 0x3F)); s += char(0x80 | (code & 0x3F)); }
                    break;
                }
                default: s += e;
                }
            } else {
                s += c;
            }
        }
        if (pos_ >= text_.size()) error("unterminated JSON string");
        ++pos_;
        return s;
    }

    std::string text_, file_;
    std::size_t pos_ = 0;
    int line_ = 1;
};

bool sameTime(double a, double b)
{
    return std::abs(a - b) <= 1e-9 * std::max(std::abs(a), std::abs(b));
}

// ---- reading particles.vtu: our own validating reader -----------------------------------------
//
// The whole file is read into memory, its XML header (everything before <AppendedData>)
// parsed by a small strict parser (no DTDs, no entities beyond the five predefined ones, a
// bounded depth), the one Piece's arrays located, and each array's data checked against the
// size it must have (NumberOfPoints x components x type size, NumberOfCells for the cells)
// before anything of that size is allocated: the '_' marker, the block header (number of
// blocks, block size, last block size, compressed sizes) against the bytes that are really
// there, every zlib block inflating to exactly its stated size. Accepted: ascii, binary
// (base64, inline) and appended (raw or base64) arrays, UInt32/UInt64 headers, no compressor
// or vtkZLibDataCompressor, little-endian.

enum class ValueType { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, unknown };

ValueType valueType(const std::string& s)
{
    static const std::pair<const char*, ValueType> names[] = {
        {"Int8", ValueType::int8},       {"UInt8", ValueType::uint8},     {"Int16", ValueType::int16},
        {"UInt16", ValueType::uint16},   {"Int32", ValueType::int32},     {"UInt32", ValueType::uint32},
        {"Int64", ValueType::int64},     {"UInt64", ValueType::uint64},   {"Float32", ValueType::float32},
        {"Float64", ValueType::float64}};
    for (const auto& [name, t] : names)
        if (s == name) return t;
    return ValueType::unknown;
}

std::size_t sizeOf(ValueType t)
{
    switch (t) {
    case ValueType::int8: case ValueType::uint8: return 1;
    case ValueType::int16: case ValueType::uint16: return 2;
    case ValueType::int32: case ValueType::uint32: case ValueType::float32: return 4;
    case ValueType::int64: case ValueType::uint64: case ValueType::float64: return 8;
    default: return 0;
    }
}

bool isInteger(ValueType t) { return t != ValueType::float32 && t != ValueType::float64 && t != ValueType::unknown; }

/// Value i of little-endian bytes of type t, as a double / as an integer.
template <class T> T load(const unsigned char* p)
{
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

double doubleAt(ValueType t, const unsigned char* b, std::size_t i)
{
    switch (t) {
    case ValueType::int8: return load<std::int8_t>(b + i);
    case ValueType::uint8: return load<std::uint8_t>(b + i);
    case ValueType::int16: return load<std::int16_t>(b + 2 * i);
    case ValueType::uint16: return load<std::uint16_t>(b + 2 * i);
    case ValueType::int32: return load<std::int32_t>(b + 4 * i);
    case ValueType::uint32: return load<std::uint32_t>(b + 4 * i);
    case ValueType::int64: return double(load<std::int64_t>(b + 8 * i));
    case ValueType::uint64: return double(load<std::uint64_t>(b + 8 * i));
    case ValueType::float32: return load<float>(b + 4 * i);
    case ValueType::float64: return load<double>(b + 8 * i);
    default: return 0;
    }
}

/// Integer value i (types checked by the caller to be integers); UInt64 above 2^63 saturates.
std::int64_t integerAt(ValueType t, const unsigned char* b, std::size_t i)
{
    switch (t) {
    case ValueType::int8: return load<std::int8_t>(b + i);
    case ValueType::uint8: return load<std::uint8_t>(b + i);
    case ValueType::int16: return load<std::int16_t>(b + 2 * i);
    case ValueType::uint16: return load<std::uint16_t>(b + 2 * i);
    case ValueType::int32: return load<std::int32_t>(b + 4 * i);
    case ValueType::uint32: return load<std::uint32_t>(b + 4 * i);
    case ValueType::int64: return load<std::int64_t>(b + 8 * i);
    case ValueType::uint64: {
        const auto v = load<std::uint64_t>(b + 8 * i);
        return v > std::uint64_t(std::numeric_limits<std::int64_t>::max()) ? std::numeric_limits<std::int64_t>::max()
                                                                            : std::int64_t(v);
    }
    default: return 0;
    }
}

/// An element of the XML header: its name, attributes, character data (DataArray only) and
/// children.
struct XmlElement
{
    std::string name;
    std::vector<std::pair<std::string, std::string>> attributes;
    std::string text;
    std::vector<XmlElement> children;
    std::size_t position = 0; // byte offset of '<' in the file

    const std::string* attribute(const char* key) const
    {
        for (const auto& [k, v] : attributes)
            if (k == key) return &v;
        return nullptr;
    }
    std::vector<const XmlElement*> childrenNamed(const char* n) const
    {
        std::vector<const XmlElement*> out;
        for (const auto& c : children)
            if (c.name == n) out.push_back(&c);
        return out;
    }
};

/// The strict XML parser of the header. Stops at the start tag <AppendedData ...> (a child of
/// the root), whose attributes and the offset after its '>' it records.
class XmlHeaderParser
{
public:
    XmlHeaderParser(const fs::path& file, std::string_view bytes) : file_(file), s_(bytes) {}

    XmlElement root;
    const XmlElement* appended = nullptr; // the AppendedData element, if any
    std::size_t appendedStart = 0;        // offset after its '>'

    void parse()
    {
        if (s_.compare(0, 3, "\xEF\xBB\xBF") == 0) pos_ = 3;
        // Prolog: the XML declaration, processing instructions, comments.
        for (;;) {
            skipSpace();
            if (startsWith("<?")) skipPast("?>", "an unterminated processing instruction");
            else if (startsWith("<!--")) skipPast("-->", "an unterminated comment");
            else if (startsWith("<!")) error("DOCTYPE and other declarations are not supported in particle files");
            else break;
        }
        if (pos_ >= s_.size() || s_[pos_] != '<') error("expected the <VTKFile> element");

        std::vector<XmlElement*> open;
        if (!startTag(root)) open.push_back(&root);
        while (!open.empty()) {
            XmlElement& top = *open.back();
            if (pos_ >= s_.size()) error("unexpected end of the XML header (unclosed <" + top.name + ">)");
            const char c = s_[pos_];
            if (c != '<') {
                const std::size_t end = s_.find('<', pos_);
                const std::size_t stop = end == std::string::npos ? s_.size() : end;
                // Text is kept for DataArray only (InformationKey values are not used).
                if (top.name == "DataArray") {
                    const std::string_view segment = s_.substr(pos_, stop - pos_);
                    if (segment.find('&') != std::string_view::npos)
                        error("an entity reference in the data of a DataArray");
                    if (!top.text.empty()) top.text += ' '; // text on both sides of a child
                    top.text.append(segment);
                }
                pos_ = stop;
                continue;
            }
            if (startsWith("<!--")) { skipPast("-->", "an unterminated comment"); continue; }
            if (startsWith("<?")) { skipPast("?>", "an unterminated processing instruction"); continue; }
            if (startsWith("<!")) error("CDATA sections and declarations are not supported in particle files");
            if (startsWith("</")) {
                pos_ += 2;
                const std::string name = xmlName();
                skipSpace();
                expect('>', "'>' closing </" + name);
                if (name != top.name) error("</" + name + "> closes <" + top.name + ">");
                open.pop_back();
                continue;
            }
            if (open.size() >= 16) error("XML elements nested too deeply");
            top.children.emplace_back();
            XmlElement& child = top.children.back();
            const bool empty = startTag(child);
            if (child.name == "AppendedData") {
                if (open.size() != 1) error("<AppendedData> must be a child of <VTKFile>");
                if (empty) error("<AppendedData/> without data");
                appended = &child;
                appendedStart = pos_;
                return;
            }
            if (!empty) open.push_back(&child);
        }
        // After the root: only white space, comments and processing instructions.
        for (;;) {
            skipSpace();
            if (pos_ >= s_.size()) break;
            if (startsWith("<!--")) skipPast("-->", "an unterminated comment");
            else if (startsWith("<?")) skipPast("?>", "an unterminated processing instruction");
            else error("unexpected content after </" + root.name + ">");
        }
    }

private:
    [[noreturn]] void error(const std::string& what) const
    {
        fileError(file_, "malformed XML in the particle file at byte " + std::to_string(pos_) + ": " + what);
    }
    static bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }
    static bool isNameChar(char c)
    {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == ':' || c == '-' || c == '.';
    }
    void skipSpace()
    {
        while (pos_ < s_.size() && isSpace(s_[pos_])) ++pos_;
    }
    bool startsWith(const char* t) const { return s_.compare(pos_, std::strlen(t), t) == 0; }
    void skipPast(const char* t, const char* what)
    {
        const std::size_t at = s_.find(t, pos_);
        if (at == std::string::npos) error(what);
        pos_ = at + std::strlen(t);
    }
    void expect(char c, const std::string& what)
    {
        if (pos_ >= s_.size() || s_[pos_] != c) error("expected " + what);
        ++pos_;
    }
    std::string xmlName()
    {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && isNameChar(s_[pos_])) ++pos_;
        if (pos_ == start || pos_ - start > 64) error("expected an XML name");
        return std::string(s_.substr(start, pos_ - start));
    }
    /// Parses <name attr="value" ...> or <name .../> at pos_; true for the empty form.
    bool startTag(XmlElement& e)
    {
        e.position = pos_;
        expect('<', "'<'");
        e.name = xmlName();
        for (;;) {
            const std::size_t before = pos_;
            skipSpace();
            if (pos_ >= s_.size()) error("unterminated <" + e.name + "> tag");
            if (s_[pos_] == '>') { ++pos_; return false; }
            if (startsWith("/>")) { pos_ += 2; return true; }
            if (pos_ == before) error("expected white space between the attributes of <" + e.name + ">");
            std::string key = xmlName();
            skipSpace();
            expect('=', "'=' after the attribute " + key);
            skipSpace();
            if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) error("expected a quoted value of " + key);
            const char quote = s_[pos_++];
            const std::size_t end = s_.find(quote, pos_);
            if (end == std::string::npos) error("unterminated value of " + key);
            std::string value = unescape(std::string(s_.substr(pos_, end - pos_)));
            pos_ = end + 1;
            if (e.attribute(key.c_str())) error("attribute " + key + " given twice in <" + e.name + ">");
            if (e.attributes.size() >= 64) error("too many attributes in <" + e.name + ">");
            e.attributes.emplace_back(std::move(key), std::move(value));
        }
    }
    std::string unescape(const std::string& v) const
    {
        if (v.find('<') != std::string::npos) error("'<' in an attribute value");
        if (v.find('&') == std::string::npos) return v;
        std::string out;
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (v[i] != '&') { out += v[i]; continue; }
            static const std::pair<const char*, char> entities[] = {
                {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
            bool known = false;
            for (const auto& [name, c] : entities)
                if (v.compare(i, std::strlen(name), name) == 0) {
                    out += c;
                    i += std::strlen(name) - 1;
                    known = true;
                    break;
                }
            if (!known) error("an unsupported entity reference in an attribute value");
        }
        return out;
    }

    const fs::path& file_;
    std::string_view s_;
    std::size_t pos_ = 0;
};

/// A non-negative integer attribute (counts, offsets); `limit` bounds it.
std::uint64_t countAttribute(const fs::path& file, const XmlElement& e, const char* key, const std::string& where,
                             std::uint64_t limit, const std::uint64_t* fallback = nullptr)
{
    const std::string* v = e.attribute(key);
    if (!v) {
        if (fallback) return *fallback;
        fileError(file, where + " has no " + key + " (expected a count)");
    }
    std::uint64_t n = 0;
    bool ok = !v->empty() && v->size() <= 20;
    for (char c : *v) {
        if (c < '0' || c > '9') { ok = false; break; }
        n = n * 10 + std::uint64_t(c - '0');
    }
    if (!ok || n > limit)
        fileError(file, where + " has " + key + "=\"" + shown(*v) + "\", expected a whole number up to " +
                            std::to_string(limit));
    return n;
}

/// Decodes base64 text, skipping white space; a group padded with '=' may be followed by
/// another encoded part (VTK encodes a block header and the data apart).
class Base64Reader
{
public:
    Base64Reader(const char* begin, const char* end) : p_(begin), end_(end) {}
    /// Reads n bytes into out; false when the text ends first or is not base64.
    bool read(unsigned char* out, std::size_t n)
    {
        while (n > 0) {
            if (have_ == used_ && !group()) return false;
            const std::size_t k = std::min(n, have_ - used_);
            std::memcpy(out, buf_ + used_, k);
            used_ += k;
            out += k;
            n -= k;
        }
        return true;
    }
    /// At most this many bytes remain (the undecoded text's length x 3/4).
    std::uint64_t bound() const { return std::uint64_t(end_ - p_) / 4 * 3 + 3 + (have_ - used_); }
    bool bad() const { return bad_; }

private:
    static int value(char c)
    {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    }
    bool group()
    {
        int v[4];
        int pad = 0;
        for (int k = 0; k < 4; ++k) {
            while (p_ < end_ && (*p_ == ' ' || *p_ == '\n' || *p_ == '\r' || *p_ == '\t')) ++p_;
            if (p_ == end_) return false;
            const char c = *p_++;
            if (c == '=' && k >= 2) { v[k] = 0; ++pad; continue; }
            if (pad || (v[k] = value(c)) < 0) { bad_ = true; return false; }
        }
        const std::uint32_t w = std::uint32_t(v[0]) << 18 | std::uint32_t(v[1]) << 12 | std::uint32_t(v[2]) << 6 | std::uint32_t(v[3]);
        buf_[0] = (unsigned char)(w >> 16);
        buf_[1] = (unsigned char)(w >> 8);
        buf_[2] = (unsigned char)w;
        have_ = std::size_t(3 - pad);
        used_ = 0;
        return true;
    }
    const char* p_;
    const char* end_;
    unsigned char buf_[3] = {0, 0, 0};
    std::size_t have_ = 0, used_ = 0;
    bool bad_ = false;
};

/// The bytes of one array's data: raw (appended) or base64 (inline binary, appended base64).
class DataSource
{
public:
    DataSource(const unsigned char* begin, const unsigned char* end) : raw_(true), p_(begin), end_(end), b64_(nullptr, nullptr) {}
    DataSource(const char* begin, const char* end) : raw_(false), b64_(begin, end) {}

    std::uint64_t bound() const { return raw_ ? std::uint64_t(end_ - p_) : b64_.bound(); }
    /// The next n bytes: a pointer into the file (raw) or into `scratch` (decoded); null when
    /// the data ends first.
    const unsigned char* take(std::size_t n, std::vector<unsigned char>& scratch)
    {
        if (raw_) {
            if (std::uint64_t(end_ - p_) < n) return nullptr;
            const unsigned char* at = p_;
            p_ += n;
            return at;
        }
        if (n > b64_.bound()) return nullptr;
        scratch.resize(n);
        return b64_.read(scratch.data(), n) ? scratch.data() : nullptr;
    }

private:
    bool raw_;
    const unsigned char* p_ = nullptr;
    const unsigned char* end_ = nullptr;
    Base64Reader b64_;
};

/// An array's data, `count` values of `type`, little-endian, in a buffer of its own.
struct ArrayData
{
    ValueType type = ValueType::unknown;
    std::size_t count = 0;
    unsigned char* ptr = nullptr;             // the caller's memory, or own's
    std::unique_ptr<unsigned char[]> own;
    const unsigned char* data() const { return ptr; }
    /// Memory for the values, once their size is checked: the caller's, or new (untouched,
    /// so not resident until written).
    unsigned char* allocate(std::uint64_t bytes)
    {
        if (!ptr) {
            own.reset(new unsigned char[std::size_t(std::max<std::uint64_t>(1, bytes))]);
            ptr = own.get();
        }
        return ptr;
    }
};

class VtuReader
{
public:
    VtuReader(const fs::path& file, std::string_view bytes) : file_(file), bytes_(bytes) {}

    ParticleSet read();

private:
    [[noreturn]] void error(const std::string& what) const { fileError(file_, what); }
    [[noreturn]] void dataError(const std::string& where, const std::string& what) const
    {
        error("unreadable particle file (" + where + ": " + what + ")");
    }

    const XmlElement* array(const XmlElement* parent, const char* name, const std::string& kind) const;
    ArrayData decode(const XmlElement& e, const std::string& where, ValueType type, std::uint64_t count,
                     void* into = nullptr) const;
    void decodeAscii(const std::string& text, const std::string& where, ArrayData& out) const;
    void decodeBinary(DataSource& src, const std::string& where, ArrayData& out) const;
    ArrayData pointArray(const XmlElement* pointData, const char* name, ValueType type, const char* typeName,
                         int components, void* into = nullptr) const;
    double fieldValue(const XmlElement* fieldData, const char* name) const;

    const fs::path& file_;
    std::string_view bytes_;
    std::size_t headerBytes_ = 4;
    bool zlib_ = false;
    // Appended data: [start, end) after '_' up to </AppendedData>; base64 or raw.
    bool appended_ = false, appendedBase64_ = false;
    std::size_t appendedBegin_ = 0, appendedEnd_ = 0;
    std::uint64_t numberOfPoints_ = 0;
    vtkSmartPointer<vtkZLibDataCompressor> inflater_;
    vtkSmartPointer<vtkCallbackCommand> quiet_;
};

const XmlElement* VtuReader::array(const XmlElement* parent, const char* name, const std::string& kind) const
{
    const XmlElement* found = nullptr;
    if (!parent) return nullptr;
    for (const XmlElement* a : parent->childrenNamed("DataArray")) {
        const std::string* n = a->attribute("Name");
        if (!n || *n != name) continue;
        if (found) error("two " + kind + " arrays named '" + name + "'");
        found = a;
    }
    return found;
}

ArrayData VtuReader::decode(const XmlElement& e, const std::string& where, ValueType type, std::uint64_t count,
                            void* into) const
{
    ArrayData out;
    out.type = type;
    out.count = std::size_t(count);
    out.ptr = static_cast<unsigned char*>(into);
    const std::string* format = e.attribute("format");
    const std::string f = format ? *format : std::string("ascii");
    if (f == "ascii") {
        decodeAscii(e.text, where, out);
        return out;
    }
    for (char c : e.text)
        if (f == "appended" && !(c == ' ' || c == '\n' || c == '\r' || c == '\t'))
            dataError(where, "text inside an appended DataArray");
    if (f == "binary") {
        DataSource src(e.text.data(), e.text.data() + e.text.size());
        decodeBinary(src, where, out);
        return out;
    }
    if (f == "appended") {
        if (!appended_) dataError(where, "format=\"appended\" but the file has no <AppendedData>");
        const std::uint64_t offset = countAttribute(file_, e, "offset", where, std::numeric_limits<std::uint64_t>::max() / 2);
        if (offset >= appendedEnd_ - appendedBegin_)
            dataError(where, "offset " + std::to_string(offset) + " is past the end of the appended data (" +
                                 std::to_string(appendedEnd_ - appendedBegin_) + " bytes)");
        if (appendedBase64_) {
            DataSource src(bytes_.data() + appendedBegin_ + offset, bytes_.data() + appendedEnd_);
            decodeBinary(src, where, out);
        } else {
            const auto* base = reinterpret_cast<const unsigned char*>(bytes_.data());
            DataSource src(base + appendedBegin_ + offset, base + appendedEnd_);
            decodeBinary(src, where, out);
        }
        return out;
    }
    dataError(where, "format=\"" + shown(f) + "\" is not supported (expected ascii, binary or appended)");
}

void VtuReader::decodeAscii(const std::string& text, const std::string& where, ArrayData& out) const
{
    const std::size_t size = sizeOf(out.type);
    // Never more values than the text has numbers: allocate after counting them.
    std::size_t tokens = 0;
    for (std::size_t i = 0; i < text.size();) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        if (i == text.size()) break;
        ++tokens;
        while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    }
    if (tokens != out.count)
        dataError(where, "has " + std::to_string(tokens) + " values, expected " + std::to_string(out.count));
    unsigned char* dst = out.allocate(std::uint64_t(out.count) * size);
    char token[80];
    std::size_t k = 0;
    for (std::size_t i = 0; i < text.size();) {
        while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        if (i == text.size()) break;
        const std::size_t start = i;
        while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
        const std::size_t len = i - start;
        const auto bad = [&] {
            dataError(where, "value " + std::to_string(k) + " '" + shown(std::string_view(text).substr(start, len)) +
                                 "' is not a number of its type");
        };
        if (len >= sizeof token) bad();
        std::memcpy(token, text.data() + start, len);
        token[len] = '\0';
        char* end = nullptr;
        errno = 0;
        unsigned char* at = dst + k * size;
        if (out.type == ValueType::float32) {
            const float v = std::strtof(token, &end);
            std::memcpy(at, &v, 4);
        } else if (out.type == ValueType::float64) {
            const double v = std::strtod(token, &end);
            std::memcpy(at, &v, 8);
        } else if (out.type == ValueType::uint64) {
            if (token[0] == '-') bad();
            const unsigned long long v = std::strtoull(token, &end, 10);
            std::memcpy(at, &v, 8);
        } else {
            const long long v = std::strtoll(token, &end, 10);
            const auto store = [&](auto typed) {
                using T = decltype(typed);
                if (v < (long long)std::numeric_limits<T>::min() || v > (long long)std::numeric_limits<T>::max()) bad();
                const T t = T(v);
                std::memcpy(at, &t, sizeof t);
            };
            switch (out.type) {
            case ValueType::int8: store(std::int8_t()); break;
            case ValueType::uint8: store(std::uint8_t()); break;
            case ValueType::int16: store(std::int16_t()); break;
            case ValueType::uint16: store(std::uint16_t()); break;
            case ValueType::int32: store(std::int32_t()); break;
            case ValueType::uint32: store(std::uint32_t()); break;
            default: store(std::int64_t()); break;
            }
        }
        if (end != token + len || (errno == ERANGE && isInteger(out.type))) bad();
        ++k;
    }
}

void VtuReader::decodeBinary(DataSource& src, const std::string& where, ArrayData& out) const
{
    const std::uint64_t expected = std::uint64_t(out.count) * sizeOf(out.type);
    const std::string expectedText = std::to_string(expected) + " bytes (" + std::to_string(out.count) + " values)";
    std::vector<unsigned char> scratch;
    const auto word = [&](const char* what) -> std::uint64_t {
        const unsigned char* p = src.take(headerBytes_, scratch);
        if (!p) dataError(where, std::string("the data ends in the block header (") + what + ")");
        return headerBytes_ == 8 ? load<std::uint64_t>(p) : load<std::uint32_t>(p);
    };
    if (!zlib_) {
        const std::uint64_t size = word("data size");
        if (size != expected)
            dataError(where, "the block header gives " + std::to_string(size) + " bytes, expected " + expectedText);
        if (expected > src.bound())
            dataError(where, "the file ends before the " + std::to_string(expected) + " bytes of data");
        const unsigned char* p = src.take(std::size_t(expected), scratch);
        if (!p) dataError(where, "the file ends before the " + std::to_string(expected) + " bytes of data");
        if (expected) std::memcpy(out.allocate(expected), p, std::size_t(expected));
        return;
    }

    const std::uint64_t blocks = word("number of blocks");
    const std::uint64_t blockSize = word("block size");
    const std::uint64_t lastWord = word("last block size");
    if (blocks > src.bound() / headerBytes_)
        dataError(where, "the block header gives " + std::to_string(blocks) + " blocks, more than the file holds");
    std::vector<std::uint64_t> compressed(static_cast<std::size_t>(blocks));
    for (auto& c : compressed) c = word("compressed block sizes");
    if (blocks == 0) {
        if (expected != 0) dataError(where, "the block header gives no data blocks, expected " + expectedText);
        out.allocate(0);
        return;
    }
    if (blockSize == 0) dataError(where, "the block header gives a block size of 0");
    const std::uint64_t last = lastWord ? lastWord : blockSize;
    if (last > blockSize)
        dataError(where, "the last block (" + std::to_string(last) + " bytes) is larger than the block size (" +
                             std::to_string(blockSize) + ")");
    if (last > expected || (expected - last) % blockSize != 0 || (expected - last) / blockSize != blocks - 1)
        dataError(where, "the block header gives " + std::to_string(blocks) + " blocks of " + std::to_string(blockSize) +
                             " bytes, the last of " + std::to_string(last) + ", expected " + expectedText);
    std::uint64_t total = 0;
    for (std::size_t b = 0; b < compressed.size(); ++b) {
        const std::uint64_t size = b + 1 == compressed.size() ? last : blockSize;
        if (compressed[b] > src.bound() || total + compressed[b] > src.bound())
            dataError(where, "compressed block " + std::to_string(b) + " of " + std::to_string(compressed[b]) +
                                 " bytes runs past the end of the file");
        // zlib inflates at most 1032:1; a block claiming more is corrupt.
        if (size / 1032 > compressed[b] + 1)
            dataError(where, "compressed block " + std::to_string(b) + " of " + std::to_string(compressed[b]) +
                                 " bytes cannot inflate to " + std::to_string(size) + " bytes");
        total += compressed[b];
    }
    unsigned char* dst = out.allocate(expected);
    for (std::size_t b = 0; b < compressed.size(); ++b) {
        const std::uint64_t size = b + 1 == compressed.size() ? last : blockSize;
        const unsigned char* p = src.take(std::size_t(compressed[b]), scratch);
        if (!p) dataError(where, "compressed block " + std::to_string(b) + " runs past the end of the data");
        const std::size_t got = inflater_->Uncompress(p, std::size_t(compressed[b]),
                                                      dst + std::size_t(b * blockSize), std::size_t(size));
        if (got != size)
            dataError(where, "compressed block " + std::to_string(b) + " does not inflate to its " +
                                 std::to_string(size) + " bytes (corrupted zlib data)");
    }
}

ArrayData VtuReader::pointArray(const XmlElement* pointData, const char* name, ValueType type,
                                const char* typeName, int components, void* into) const
{
    const std::string where = std::string("point-data array '") + name + "'";
    const XmlElement* a = array(pointData, name, "point-data");
    if (!a)
        error(std::string("missing point-data array '") + name + "' (expected " + typeName +
              (components > 1 ? " x " + std::to_string(components) : "") + ")");
    const std::string* t = a->attribute("type");
    if (!t || valueType(*t) != type)
        error(where + " is " + (t ? shown(*t) : std::string("untyped")) + ", expected " + typeName);
    const std::uint64_t one = 1;
    const std::uint64_t comps = countAttribute(file_, *a, "NumberOfComponents", where, 1024, &one);
    if (comps != std::uint64_t(components))
        error(where + " has " + std::to_string(comps) + " components, expected " + std::to_string(components));
    return decode(*a, where, type, numberOfPoints_ * comps, into);
}

double VtuReader::fieldValue(const XmlElement* fieldData, const char* name) const
{
    const std::string where = std::string("field-data '") + name + "'";
    const XmlElement* a = array(fieldData, name, "field-data");
    if (!a) error(std::string("missing field-data value '") + name + "' (expected one number)");
    const std::string* t = a->attribute("type");
    const ValueType type = t ? valueType(*t) : ValueType::unknown;
    if (type == ValueType::unknown)
        error(where + " is " + (t ? shown(*t) : std::string("untyped")) + ", expected a number (Float64, Int32, ...)");
    const std::uint64_t one = 1;
    const std::uint64_t tuples = countAttribute(file_, *a, "NumberOfTuples", where, std::uint64_t(1) << 40, &one);
    const std::uint64_t comps = countAttribute(file_, *a, "NumberOfComponents", where, 1024, &one);
    if (tuples * comps != 1)
        error(where + " has " + std::to_string(tuples * comps) + " values, expected one");
    const ArrayData d = decode(*a, where, type, 1);
    const double v = doubleAt(type, d.data(), 0);
    if (!std::isfinite(v)) error(where + " is not a finite number");
    return v;
}

ParticleSet VtuReader::read()
{
    XmlHeaderParser xml(file_, bytes_);
    xml.parse();
    const XmlElement& root = xml.root;
    if (root.name != "VTKFile") error("not a VTK XML file (expected a <VTKFile> element)");
    const std::string* type = root.attribute("type");
    if (!type || *type != "UnstructuredGrid")
        error("not a VTK UnstructuredGrid file (expected type=\"UnstructuredGrid\")");
    if (const std::string* order = root.attribute("byte_order"); order && *order != "LittleEndian")
        error("byte_order=\"" + shown(*order) + "\" is not supported (expected LittleEndian)");
    if (const std::string* h = root.attribute("header_type")) {
        if (*h == "UInt64") headerBytes_ = 8;
        else if (*h != "UInt32")
            error("header_type=\"" + shown(*h) + "\" is not supported (expected UInt32 or UInt64)");
    }
    if (const std::string* c = root.attribute("compressor"); c && !c->empty()) {
        if (*c != "vtkZLibDataCompressor")
            error("compressor=\"" + shown(*c) + "\" is not supported (expected vtkZLibDataCompressor or none)");
        zlib_ = true;
        inflater_ = vtkSmartPointer<vtkZLibDataCompressor>::New();
        // A corrupt block is our InputError: VTK's message about it goes to an observer that
        // drops it, not to the terminal (and not through the process-wide output window, so
        // that reads on several threads need no lock).
        quiet_ = vtkSmartPointer<vtkCallbackCommand>::New();
        quiet_->SetCallback([](vtkObject*, unsigned long, void*, void*) {});
        inflater_->AddObserver(vtkCommand::ErrorEvent, quiet_);
        inflater_->AddObserver(vtkCommand::WarningEvent, quiet_);
    }
    if (xml.appended) {
        const std::string* enc = xml.appended->attribute("encoding");
        if (!enc || (*enc != "raw" && *enc != "base64"))
            error("<AppendedData> encoding=\"" + (enc ? shown(*enc) : std::string()) +
                  "\" is not supported (expected raw or base64)");
        appendedBase64_ = *enc == "base64";
        std::size_t at = xml.appendedStart;
        while (at < bytes_.size() && std::isspace(static_cast<unsigned char>(bytes_[at]))) ++at;
        if (at >= bytes_.size() || bytes_[at] != '_')
            error("unreadable particle file (the appended data does not start with '_')");
        const std::size_t end = bytes_.rfind("</AppendedData>");
        if (end == std::string::npos || end <= at)
            error("truncated particle file (no </AppendedData> after the appended data)");
        appended_ = true;
        appendedBegin_ = at + 1;
        appendedEnd_ = end;
        if (appendedEnd_ == appendedBegin_) error("unreadable particle file (the appended data is empty)");
    }

    const auto grids = root.childrenNamed("UnstructuredGrid");
    if (grids.size() != 1) error("expected one <UnstructuredGrid> in <VTKFile>, found " + std::to_string(grids.size()));
    const XmlElement& grid = *grids[0];
    const auto pieces = grid.childrenNamed("Piece");
    if (pieces.size() != 1) error("expected one <Piece> in <UnstructuredGrid>, found " + std::to_string(pieces.size()));
    const XmlElement& piece = *pieces[0];
    const auto fieldDatas = grid.childrenNamed("FieldData");
    if (fieldDatas.size() > 1) error("more than one <FieldData>");
    const XmlElement* fieldData = fieldDatas.empty() ? nullptr : fieldDatas[0];

    // At most 2^40 particles (a file of several TB); the data's own sizes bound it further.
    const std::uint64_t n = countAttribute(file_, piece, "NumberOfPoints", "<Piece>", std::uint64_t(1) << 40);
    const std::uint64_t cells = countAttribute(file_, piece, "NumberOfCells", "<Piece>", std::uint64_t(1) << 40);
    numberOfPoints_ = n;
    if (cells != n)
        error(std::to_string(cells) + " cells for " + std::to_string(n) + " points, expected one vertex per particle");

    const auto single = [&](const XmlElement& parent, const char* name) -> const XmlElement* {
        const auto all = parent.childrenNamed(name);
        if (all.size() > 1) error(std::string("more than one <") + name + "> in <" + parent.name + ">");
        return all.empty() ? nullptr : all[0];
    };
    const XmlElement* pointsElement = single(piece, "Points");
    const XmlElement* cellsElement = single(piece, "Cells");
    const XmlElement* pointData = single(piece, "PointData");

    ParticleSet s;
    s.time = fieldValue(fieldData, "TimeValue");
    s.dp = fieldValue(fieldData, "dp");
    s.h = fieldValue(fieldData, "h");
    const double dim = fieldValue(fieldData, "dimension");
    if (dim != 2 && dim != 3) error("field-data 'dimension' is " + shortestDecimal(dim) + ", expected 2 or 3");
    s.dimension = int(dim);

    // Points: Float32 x 3.
    ArrayData xyz;
    if (n > 0 || pointsElement) {
        const auto arrays = pointsElement ? pointsElement->childrenNamed("DataArray") : std::vector<const XmlElement*>{};
        if (arrays.size() != 1) error("no Points (expected Float32 x 3 positions)");
        const std::string* t = arrays[0]->attribute("type");
        if (!t || valueType(*t) != ValueType::float32)
            error("Points are " + (t ? shown(*t) : std::string("untyped")) + ", expected Float32");
        const std::uint64_t one = 1;
        const std::uint64_t comps = countAttribute(file_, *arrays[0], "NumberOfComponents", "Points", 1024, &one);
        if (comps != 3) error("Points have " + std::to_string(comps) + " components, expected 3");
        xyz = decode(*arrays[0], "Points", ValueType::float32, 3 * n);
    }

    // Cells: one VTK_VERTEX per particle (offsets are each cell's end: 1, 2, ..., n).
    if (n > 0 || cellsElement) {
        if (!cellsElement) error("no Cells (expected one vertex per particle)");
        const auto cellArray = [&](const char* name, bool integer) -> const XmlElement* {
            const XmlElement* a = array(cellsElement, name, "cell");
            if (!a) error(std::string("missing cell array '") + name + "' (expected one vertex per particle)");
            const std::string* t = a->attribute("type");
            const ValueType vt = t ? valueType(*t) : ValueType::unknown;
            if (integer && !isInteger(vt))
                error(std::string("cell array '") + name + "' is " + (t ? shown(*t) : std::string("untyped")) +
                      ", expected an integer type (Int32, Int64, UInt8)");
            const std::uint64_t one = 1;
            if (countAttribute(file_, *a, "NumberOfComponents", std::string("cell array '") + name + "'", 1024, &one) != 1)
                error(std::string("cell array '") + name + "' has several components, expected 1");
            return a;
        };
        const XmlElement* offsets = cellArray("offsets", true);
        const XmlElement* types = cellArray("types", true);
        const XmlElement* connectivity = cellArray("connectivity", true);
        const ArrayData o = decode(*offsets, "cell array 'offsets'", valueType(*offsets->attribute("type")), n);
        for (std::size_t i = 0; i < n; ++i)
            if (integerAt(o.type, o.data(), i) != std::int64_t(i + 1))
                error("cell " + std::to_string(i) + " ends at offset " + std::to_string(integerAt(o.type, o.data(), i)) +
                      ", expected " + std::to_string(i + 1) + " (one vertex per particle)");
        const ArrayData t = decode(*types, "cell array 'types'", valueType(*types->attribute("type")), n);
        for (std::size_t i = 0; i < n; ++i)
            if (integerAt(t.type, t.data(), i) != VTK_VERTEX)
                error("cell " + std::to_string(i) + " is not a VTK_VERTEX (expected one vertex per particle)");
        // The connectivity is checked for its size; the particles do not use it.
        (void)decode(*connectivity, "cell array 'connectivity'", valueType(*connectivity->attribute("type")), n);
    }

    // The Points (required for any particle) have shown the count to be real: the particle
    // set may now take it, and the scalar arrays go straight into it.
    s.resize(std::size_t(n));
    const ArrayData u = pointArray(pointData, "U", ValueType::float32, "Float32", 3);
    pointArray(pointData, "p", ValueType::float32, "Float32", 1, s.p.data());
    pointArray(pointData, "rho", ValueType::float32, "Float32", 1, s.rho.data());
    pointArray(pointData, "type", ValueType::int32, "Int32", 1, s.type.data());
    static_assert(sizeof(s.id[0]) == 8 && sizeof(s.type[0]) == 4 && sizeof(s.p[0]) == 4);
    pointArray(pointData, "id", ValueType::int64, "Int64", 1, s.id.data());
    if (n > 0) {
        const unsigned char* px = xyz.data();
        const unsigned char* pu = u.data();
        for (std::size_t i = 0; i < n; ++i) {
            float v[3], w[3];
            std::memcpy(v, px + 12 * i, 12);
            std::memcpy(w, pu + 12 * i, 12);
            s.x[i] = v[0];
            s.y[i] = v[1];
            s.z[i] = v[2];
            s.ux[i] = w[0];
            s.uy[i] = w[1];
            s.uz[i] = w[2];
        }
    }
    for (std::size_t i = 0; i < n; ++i)
        if (s.type[i] < 0)
            error("particle " + std::to_string(i) + " has type " + std::to_string(s.type[i]) +
                  ", expected 0 (fluid), 1 (boundary) or another non-negative role");
    return s;
}

// ---- zlib on several threads ------------------------------------------------------------------

/// VTK's zlib compressor, deflating each block in chunks on several threads, as pigz does:
/// every chunk but the last ends with a sync flush (an empty stored block, byte-aligned), so
/// their raw deflate streams joined make one deflate stream, which one zlib header and the
/// Adler-32 of the whole block (combined from the chunks') make one zlib stream: the block
/// inflates with any zlib, as a single-threaded one does (ParaView, meshio, our reader).
/// Each chunk starts with the 32 kB before it as its dictionary, so the file is hardly any
/// larger. At 1.2M particles zlib's deflate is about 90% of writing a file.
/// It names itself vtkZLibDataCompressor in the file (no vtkTypeMacro of its own): what it
/// writes is exactly that format.
class ParallelZLibCompressor : public vtkZLibDataCompressor
{
public:
    static ParallelZLibCompressor* New()
    {
        auto* c = new ParallelZLibCompressor;
        c->InitializeObjectBase();
        return c;
    }
    void setThreads(int threads) { threads_ = std::max(1, threads); }

    size_t GetMaximumCompressionSpace(size_t size) override
    {
        const auto chunks = chunksOf(size);
        if (chunks.size() <= 1) return vtkZLibDataCompressor::GetMaximumCompressionSpace(size);
        size_t space = 2 + 4; // zlib header and Adler-32
        for (const auto& c : chunks) space += chunkBound(c.second);
        return space;
    }

protected:
    size_t CompressBuffer(unsigned char const* in, size_t size, unsigned char* out, size_t space) override
    {
        const auto chunks = chunksOf(size);
        if (chunks.size() <= 1) return vtkZLibDataCompressor::CompressBuffer(in, size, out, space);
        struct Deflated
        {
            std::vector<unsigned char> bytes;
            uLong adler = 0;
            bool ok = false;
        };
        std::vector<Deflated> parts(chunks.size());
        auto deflateChunk = [&](std::size_t k) {
            const auto [offset, length] = chunks[k];
            Deflated& d = parts[k];
            d.bytes.resize(chunkBound(length));
            z_stream z{};
            // Raw deflate (negative window bits): the header and trailer are written once.
            if (deflateInit2(&z, GetCompressionLevel(), Z_DEFLATED, -15, 8, Z_DEFAULT_STRATEGY) != Z_OK) return;
            const std::size_t dictionary = std::min<std::size_t>(offset, 32768);
            if (dictionary > 0 && deflateSetDictionary(&z, in + offset - dictionary, uInt(dictionary)) != Z_OK)
            {
                deflateEnd(&z);
                return;
            }
            z.next_in = const_cast<Bytef*>(in + offset);
            z.avail_in = uInt(length);
            z.next_out = d.bytes.data();
            z.avail_out = uInt(d.bytes.size());
            const bool last = k + 1 == chunks.size();
            const int rc = deflate(&z, last ? Z_FINISH : Z_SYNC_FLUSH);
            d.ok = (last ? rc == Z_STREAM_END : rc == Z_OK) && z.avail_in == 0;
            d.bytes.resize(d.bytes.size() - z.avail_out);
            deflateEnd(&z);
            d.adler = adler32(1L, in + offset, uInt(length));
        };
        std::vector<std::thread> helpers;
        std::size_t onThisThread = chunks.size(); // from this chunk on, when a thread cannot start
        for (std::size_t k = 1; k < chunks.size() && onThisThread == chunks.size(); ++k)
        {
            try
            {
                helpers.emplace_back(deflateChunk, k);
            }
            catch (const std::system_error&)
            {
                onThisThread = k;
            }
        }
        deflateChunk(0);
        for (std::size_t k = onThisThread; k < chunks.size(); ++k) deflateChunk(k);
        for (auto& t : helpers) t.join();

        size_t n = 0;
        auto put = [&](unsigned char b) { out[n++] = b; };
        put(0x78); // deflate, 32 kB window
        put(0x01); // no preset dictionary; (0x78 * 256 + 0x01) % 31 == 0
        uLong adler = 1L;
        for (std::size_t k = 0; k < parts.size(); ++k)
        {
            if (!parts[k].ok || n + parts[k].bytes.size() + 4 > space) return 0; // VTK reports it
            std::memcpy(out + n, parts[k].bytes.data(), parts[k].bytes.size());
            n += parts[k].bytes.size();
            adler = adler32_combine(adler, parts[k].adler, z_off_t(chunks[k].second));
        }
        for (int shift = 24; shift >= 0; shift -= 8) put((unsigned char)((adler >> shift) & 0xff));
        return n;
    }

private:
    /// Chunks of at least 256 kB, one per thread at most.
    std::vector<std::pair<std::size_t, std::size_t>> chunksOf(std::size_t size) const
    {
        constexpr std::size_t least = 256 * 1024;
        const std::size_t count = std::max<std::size_t>(1, std::min<std::size_t>(threads_, size / least));
        std::vector<std::pair<std::size_t, std::size_t>> chunks;
        const std::size_t each = (size + count - 1) / count;
        for (std::size_t offset = 0; offset < size; offset += each)
            chunks.push_back({offset, std::min(each, size - offset)});
        return chunks;
    }
    /// A raw deflate of `length` bytes with a sync flush: zlib's bound plus the flush's
    /// empty stored block (5 bytes) and the bits before it.
    static std::size_t chunkBound(std::size_t length) { return compressBound(uLong(length)) + 16; }

    int threads_ = 1;
};

/// Threads for a file's compression: 0 takes half the host's, 1 to 8 (the other half for
/// the solver's own threads and the other files TimeWriter may be writing).
int compressionThreadsFor(int requested)
{
    if (requested > 0) return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return int(std::clamp<unsigned>(hw / 2, 1, 8));
}

} // namespace

// ---- particles.vtu ----------------------------------------------------------------------------

void writeParticles(const fs::path& file, const ParticleSet& particles, int compressionThreads)
{
    const vtkIdType n = vtkIdType(particles.size());
    for (auto* v : {&particles.y, &particles.z, &particles.ux, &particles.uy, &particles.uz,
                    &particles.p, &particles.rho})
        if (vtkIdType(v->size()) != n)
            throw std::logic_error("writeParticles: arrays of unequal length for " + file.string());
    if (vtkIdType(particles.type.size()) != n || vtkIdType(particles.id.size()) != n)
        throw std::logic_error("writeParticles: arrays of unequal length for " + file.string());

    createParentFolder(file);

    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();

    // Points and U interleaved (VTK's layout); the scalar arrays are wrapped without a copy.
    auto xyz = vtkSmartPointer<vtkFloatArray>::New();
    xyz->SetNumberOfComponents(3);
    xyz->SetNumberOfTuples(n);
    auto u = vtkSmartPointer<vtkFloatArray>::New();
    u->SetName("U");
    u->SetNumberOfComponents(3);
    u->SetNumberOfTuples(n);
    {
        float* px = xyz->GetPointer(0);
        float* pu = u->GetPointer(0);
        for (vtkIdType i = 0; i < n; ++i) {
            px[3 * i] = particles.x[i];
            px[3 * i + 1] = particles.y[i];
            px[3 * i + 2] = particles.z[i];
            pu[3 * i] = particles.ux[i];
            pu[3 * i + 1] = particles.uy[i];
            pu[3 * i + 2] = particles.uz[i];
        }
    }
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(xyz);
    grid->SetPoints(points);

    // One VTK_VERTEX per particle: connectivity 0..n-1, offsets 0..n, in 32 bits when the
    // count allows (half the memory to fill and to compress).
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    auto fillCells = [&](auto offsets, auto connectivity) {
        offsets->SetNumberOfValues(n + 1);
        connectivity->SetNumberOfValues(n);
        auto* o = offsets->GetPointer(0);
        auto* c = connectivity->GetPointer(0);
        for (vtkIdType i = 0; i < n; ++i) o[i] = c[i] = decltype(+*c)(i);
        o[n] = decltype(+*o)(n);
        cells->SetData(offsets, connectivity);
    };
    const bool small = n < vtkIdType(std::numeric_limits<std::int32_t>::max());
    if (small)
        fillCells(vtkSmartPointer<vtkTypeInt32Array>::New(), vtkSmartPointer<vtkTypeInt32Array>::New());
    else
        fillCells(vtkSmartPointer<vtkIdTypeArray>::New(), vtkSmartPointer<vtkIdTypeArray>::New());
    grid->SetCells(VTK_VERTEX, cells);

    vtkPointData* pd = grid->GetPointData();
    pd->AddArray(u);
    pd->AddArray(wrap<vtkFloatArray>("p", particles.p.data(), n, 1));
    pd->AddArray(wrap<vtkFloatArray>("rho", particles.rho.data(), n, 1));
    pd->AddArray(wrap<vtkIntArray>("type", particles.type.data(), n, 1));
    static_assert(sizeof(vtkTypeInt64Array::ValueType) == sizeof(std::int64_t));
    pd->AddArray(wrap<vtkTypeInt64Array>("id", particles.id.data(), n, 1));

    vtkFieldData* fd = grid->GetFieldData();
    fd->AddArray(scalarField<vtkDoubleArray>("TimeValue", particles.time));
    fd->AddArray(scalarField<vtkDoubleArray>("dp", particles.dp));
    fd->AddArray(scalarField<vtkDoubleArray>("h", particles.h));
    fd->AddArray(scalarField<vtkIntArray>("dimension", particles.dimension));

    const fs::path tmp = temporaryName(file);
    VtkMessageCapture capture;
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetInputData(grid);
    writer->SetFileName(tmp.c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff(); // raw binary, not base64
    auto compressor = vtkSmartPointer<ParallelZLibCompressor>::Take(ParallelZLibCompressor::New());
    compressor->setThreads(compressionThreadsFor(compressionThreads));
    // Level 1: about as small as the default for particle data and several times faster.
    compressor->SetCompressionLevel(1);
    writer->SetCompressor(compressor);
    writer->SetHeaderTypeToUInt64(); // blocks of more than 4 GB stay addressable
    // zlib allocates and clears its state for every block: 4 MB blocks instead of VTK's
    // 32 kB make that 128 times rarer (with 32 kB a fresh process wrote 1M particles 5x
    // slower), and a block holds 16 chunks of 256 kB for the compressor's threads.
    writer->SetBlockSize(std::size_t(4) << 20);
    if (small) writer->SetIdTypeToInt32();
    const int ok = writer->Write();
    if (!ok || writer->GetErrorCode() != vtkErrorCode::NoError) {
        const unsigned long code = writer->GetErrorCode();
        removeTemporary(tmp);
        std::string why = code == vtkErrorCode::OutOfDiskSpaceError ? "out of disk space"
                                                                      : capture.messages();
        if (why.empty()) why = "VTK error code " + std::to_string(code);
        throw std::runtime_error("cannot write " + file.string() + ": " + why);
    }
    replaceFile(tmp, file);
}

ParticleSet readParticles(const fs::path& file)
{
    checkVtuShape(file);
    // The whole file in memory (not cleared first: it is read over at once).
    std::unique_ptr<char[]> bytes;
    std::streamoff size = 0;
    {
        std::ifstream in(file, std::ios::binary);
        in.seekg(0, std::ios::end);
        size = in.tellg();
        in.seekg(0);
        if (!in || size <= 0) fileError(file, "cannot read the particle file");
        bytes.reset(new char[std::size_t(size)]);
        in.read(bytes.get(), size);
        if (in.gcount() != size) fileError(file, "cannot read the particle file (it changed while being read)");
    }
    try {
        return VtuReader(file, std::string_view(bytes.get(), std::size_t(size))).read();
    } catch (const std::bad_alloc&) {
        fileError(file, "unreadable particle file (not enough memory for the sizes it gives)");
    }
}

// ---- particles.vtu.series -------------------------------------------------------------------

ParticleSeries ParticleSeries::read(const fs::path& caseDir)
{
    const fs::path file = caseDir / "particles.vtu.series";
    ParticleSeries series;
    std::error_code ec;
    if (!fs::exists(file, ec)) return series;
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string(), 0, "cannot open the series file");
    std::ostringstream text;
    text << in.rdbuf();

    JsonReader json(text.str(), file.string());
    const auto doc = json.document();
    if (doc.kind != JsonReader::Value::object)
        json.error("expected a JSON object {\"file-series-version\": ..., \"files\": [...]}", doc.line);
    const auto* files = doc.member("files");
    if (!files || files->kind != JsonReader::Value::array)
        json.error("expected a \"files\" list of {\"name\": ..., \"time\": ...}", doc.line);
    for (const auto& f : files->items) {
        const auto* name = f.kind == JsonReader::Value::object ? f.member("name") : nullptr;
        const auto* time = f.kind == JsonReader::Value::object ? f.member("time") : nullptr;
        if (!name || name->kind != JsonReader::Value::string || !time ||
            time->kind != JsonReader::Value::number)
            json.error("expected {\"name\": \"<time>/particles.vtu\", \"time\": <number>}", f.line);
        series.entries_.push_back({name->str, time->num});
    }
    std::stable_sort(series.entries_.begin(), series.entries_.end(),
                     [](const Entry& a, const Entry& b) { return a.time < b.time; });
    return series;
}

void ParticleSeries::add(const std::string& timeName, double time)
{
    const std::string name = timeName + "/particles.vtu";
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.name == name || sameTime(e.time, time); }),
                   entries_.end());
    auto at = std::upper_bound(entries_.begin(), entries_.end(), time,
                               [](double t, const Entry& e) { return t < e.time; });
    entries_.insert(at, Entry{name, time});
}

void ParticleSeries::dropAfter(double time)
{
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.time > time && !sameTime(e.time, time); }),
                   entries_.end());
}

void ParticleSeries::remove(const std::string& timeName)
{
    const std::string name = timeName + "/particles.vtu";
    entries_.erase(std::remove_if(entries_.begin(), entries_.end(),
                                  [&](const Entry& e) { return e.name == name; }),
                   entries_.end());
}

void ParticleSeries::write(const fs::path& caseDir) const
{
    const fs::path file = caseDir / "particles.vtu.series";
    std::string text = "{\n  \"file-series-version\" : \"1.0\",\n  \"files\" : [";
    for (std::size_t i = 0; i < entries_.size(); ++i) {
        text += i ? ",\n" : "\n";
        text += "    { \"name\" : " + jsonQuote(entries_[i].name) +
                ", \"time\" : " + shortestDecimal(entries_[i].time) + " }";
    }
    text += entries_.empty() ? "]\n}\n" : "\n  ]\n}\n";

    createParentFolder(file);
    const fs::path tmp = temporaryName(file);
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) {
            out.close();
            removeTemporary(tmp);
            throw std::runtime_error("cannot write " + file.string() + ": " + std::strerror(errno));
        }
    }
    replaceFile(tmp, file);
}

} // namespace pcisph
