// Particle files: particles.vtu through VTK's XML UnstructuredGrid writer and reader (one
// VTK_VERTEX per particle, appended raw binary, zlib), and the particles.vtu.series JSON.
#include "io/ParticleFile.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include <unistd.h>

#include <vtkCellArray.h>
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
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "core/error/InputError.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

// ---- VTK's messages -----------------------------------------------------------------------

/// An output window that keeps VTK's messages instead of printing them: a reader failure
/// becomes one InputError of ours, not a screen of VTK text followed by it.
class CapturingOutputWindow : public vtkOutputWindow
{
public:
    static CapturingOutputWindow* New();
    vtkTypeMacro(CapturingOutputWindow, vtkOutputWindow);

    void DisplayText(const char* text) override
    {
        if (!text) return;
        (GetCurrentMessageType() == MESSAGE_TYPE_ERROR ? errors_ : others_) += text;
    }
    /// The error messages (warnings are kept apart: a file VTK merely warns about is read).
    const std::string& errors() const { return errors_; }

private:
    std::string errors_, others_;
};
vtkStandardNewMacro(CapturingOutputWindow);

/// Serialises the captures: the output window is one per process, so two threads reading or
/// writing at once would otherwise restore each other's (deleted) windows.
std::mutex vtkMessageMutex;

/// Installs a CapturingOutputWindow for its lifetime and restores the previous one. VTK 9
/// also logs each error through vtkLogger straight to stderr; that is switched off meanwhile.
class VtkMessageCapture
{
public:
    VtkMessageCapture()
        : lock_(vtkMessageMutex), previous_(vtkOutputWindow::GetInstance()),
          stderrVerbosity_(vtkLogger::GetCurrentVerbosityCutoff())
    {
        previous_->Register(nullptr);
        vtkOutputWindow::SetInstance(window_);
        vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
    }
    ~VtkMessageCapture()
    {
        vtkLogger::SetStderrVerbosity(stderrVerbosity_);
        vtkOutputWindow::SetInstance(previous_);
        previous_->UnRegister(nullptr);
    }
    VtkMessageCapture(const VtkMessageCapture&) = delete;
    VtkMessageCapture& operator=(const VtkMessageCapture&) = delete;

    /// What VTK said, without its "ERROR: In file, line" preambles and the pipeline's
    /// request dumps: "Error opening output file ...; Error code "Is a directory"".
    std::string messages() const
    {
        std::istringstream in(window_->errors());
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
    bool anyError() const { return !window_->errors().empty(); }

private:
    std::lock_guard<std::mutex> lock_;
    vtkOutputWindow* previous_;
    vtkLogger::Verbosity stderrVerbosity_;
    vtkNew<CapturingOutputWindow> window_;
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

const char* typeName(int vtkType)
{
    switch (vtkType) {
    case VTK_FLOAT: return "Float32";
    case VTK_DOUBLE: return "Float64";
    case VTK_INT: return "Int32";
    case VTK_LONG: return sizeof(long) == 8 ? "Int64" : "Int32";
    case VTK_LONG_LONG: return "Int64";
    case VTK_ID_TYPE: return sizeof(vtkIdType) == 8 ? "Int64" : "Int32";
    case VTK_CHAR:
    case VTK_SIGNED_CHAR: return "Int8";
    case VTK_UNSIGNED_CHAR: return "UInt8";
    case VTK_SHORT: return "Int16";
    case VTK_UNSIGNED_SHORT: return "UInt16";
    case VTK_UNSIGNED_INT: return "UInt32";
    case VTK_UNSIGNED_LONG:
    case VTK_UNSIGNED_LONG_LONG: return "UInt64";
    default: return "an unsupported type";
    }
}

bool isInt64(int vtkType)
{
    return vtkType == VTK_LONG_LONG || (vtkType == VTK_LONG && sizeof(long) == 8) ||
           (vtkType == VTK_ID_TYPE && sizeof(vtkIdType) == 8);
}

/// The point-data array `name`, checked for element type, components and length.
vtkDataArray* pointArray(const fs::path& file, vtkPointData* pd, const char* name,
                         const char* expectedType, bool (*typeOk)(int), int components,
                         vtkIdType n)
{
    vtkAbstractArray* a = pd->GetAbstractArray(name);
    if (!a)
        fileError(file, std::string("missing point-data array '") + name + "' (expected " +
                            expectedType + (components > 1 ? " x " + std::to_string(components) : "") +
                            ")");
    auto* d = vtkDataArray::SafeDownCast(a);
    if (!d || !typeOk(a->GetDataType()))
        fileError(file, std::string("point-data array '") + name + "' is " +
                            typeName(a->GetDataType()) + ", expected " + expectedType);
    if (d->GetNumberOfComponents() != components)
        fileError(file, std::string("point-data array '") + name + "' has " +
                            std::to_string(d->GetNumberOfComponents()) +
                            " components, expected " + std::to_string(components));
    if (d->GetNumberOfTuples() != n)
        fileError(file, std::string("point-data array '") + name + "' has " +
                            std::to_string(d->GetNumberOfTuples()) + " values, expected " +
                            std::to_string(n) + " (one per particle)");
    return d;
}

/// A field-data scalar (any numeric type, one value).
double fieldValue(const fs::path& file, vtkFieldData* fd, const char* name)
{
    vtkDataArray* a = fd ? vtkDataArray::SafeDownCast(fd->GetAbstractArray(name)) : nullptr;
    if (!a) fileError(file, std::string("missing field-data value '") + name + "' (expected one number)");
    if (a->GetNumberOfTuples() != 1 || a->GetNumberOfComponents() != 1)
        fileError(file, std::string("field-data '") + name + "' has " +
                            std::to_string(a->GetNumberOfValues()) + " values, expected one");
    const double v = a->GetComponent(0, 0);
    if (!std::isfinite(v)) fileError(file, std::string("field-data '") + name + "' is not a finite number");
    return v;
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
        if (peek() != c) error(std::string("expected '") + c + "' but found '" + text_[pos_] + "'");
        ++pos_;
    }

    Value value()
    {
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
                v.members.emplace_back(std::move(key), value());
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
                v.items.push_back(value());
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
                    unsigned code = std::stoul(text_.substr(pos_, 4), nullptr, 16);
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

} // namespace

// ---- particles.vtu ----------------------------------------------------------------------------

void writeParticles(const fs::path& file, const ParticleSet& particles)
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
    writer->SetCompressorTypeToZLib();
    // Level 1: about as small as the default for particle data and several times faster.
    writer->SetCompressionLevel(1);
    writer->SetHeaderTypeToUInt64(); // blocks of more than 4 GB stay addressable
    // zlib allocates and clears its state for every block: 1 MB blocks instead of VTK's
    // 32 kB make that 32 times rarer (a fresh process wrote 1M particles 5x slower).
    writer->SetBlockSize(std::size_t(1) << 20);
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

    VtkMessageCapture capture;
    auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    reader->SetFileName(file.c_str());
    try {
        reader->Update();
    } catch (const std::bad_alloc&) {
        // A corrupted block header asks for an absurd buffer.
        fileError(file, "unreadable particle file (corrupted data block sizes)");
    } catch (const std::exception& e) {
        fileError(file, std::string("unreadable particle file (") + e.what() + ")");
    }
    vtkUnstructuredGrid* grid = reader->GetOutput();
    if (reader->GetErrorCode() != vtkErrorCode::NoError || capture.anyError() || !grid) {
        std::string why = capture.messages();
        if (why.empty()) why = "VTK error code " + std::to_string(reader->GetErrorCode());
        fileError(file, "unreadable particle file (" + why + ")");
    }

    const vtkIdType n = grid->GetNumberOfPoints();
    if (n > 0 && !grid->GetPoints()) fileError(file, "no Points (expected Float32 x 3 positions)");
    if (grid->GetPoints() && grid->GetPoints()->GetDataType() != VTK_FLOAT)
        fileError(file, std::string("Points are ") + typeName(grid->GetPoints()->GetDataType()) +
                            ", expected Float32");
    if (grid->GetNumberOfCells() != n)
        fileError(file, std::to_string(grid->GetNumberOfCells()) + " cells for " +
                            std::to_string(n) + " points, expected one vertex per particle");
    if (vtkUnsignedCharArray* types = grid->GetCellTypesArray()) {
        const unsigned char* t = types->GetPointer(0);
        for (vtkIdType i = 0; i < types->GetNumberOfValues(); ++i)
            if (t[i] != VTK_VERTEX)
                fileError(file, "cell " + std::to_string(i) + " is not a VTK_VERTEX (expected one vertex per particle)");
    }

    vtkPointData* pd = grid->GetPointData();
    auto isFloat = [](int t) { return t == VTK_FLOAT; };
    auto isInt32 = [](int t) { return t == VTK_INT; };
    vtkDataArray* u = pointArray(file, pd, "U", "Float32", isFloat, 3, n);
    vtkDataArray* p = pointArray(file, pd, "p", "Float32", isFloat, 1, n);
    vtkDataArray* rho = pointArray(file, pd, "rho", "Float32", isFloat, 1, n);
    vtkDataArray* type = pointArray(file, pd, "type", "Int32", isInt32, 1, n);
    vtkDataArray* id = pointArray(file, pd, "id", "Int64", isInt64, 1, n);

    ParticleSet s;
    vtkFieldData* fd = grid->GetFieldData();
    s.time = fieldValue(file, fd, "TimeValue");
    s.dp = fieldValue(file, fd, "dp");
    s.h = fieldValue(file, fd, "h");
    const double dim = fieldValue(file, fd, "dimension");
    if (dim != 2 && dim != 3) fileError(file, "field-data 'dimension' is " + shortestDecimal(dim) + ", expected 2 or 3");
    s.dimension = int(dim);

    s.resize(std::size_t(n));
    if (n > 0) {
        const float* px = static_cast<const float*>(grid->GetPoints()->GetData()->GetVoidPointer(0));
        const float* pu = static_cast<const float*>(u->GetVoidPointer(0));
        for (vtkIdType i = 0; i < n; ++i) {
            s.x[i] = px[3 * i];
            s.y[i] = px[3 * i + 1];
            s.z[i] = px[3 * i + 2];
            s.ux[i] = pu[3 * i];
            s.uy[i] = pu[3 * i + 1];
            s.uz[i] = pu[3 * i + 2];
        }
        std::memcpy(s.p.data(), p->GetVoidPointer(0), sizeof(float) * std::size_t(n));
        std::memcpy(s.rho.data(), rho->GetVoidPointer(0), sizeof(float) * std::size_t(n));
        std::memcpy(s.type.data(), type->GetVoidPointer(0), sizeof(std::int32_t) * std::size_t(n));
        std::memcpy(s.id.data(), id->GetVoidPointer(0), sizeof(std::int64_t) * std::size_t(n));
    }
    for (vtkIdType i = 0; i < n; ++i)
        if (s.type[i] < 0)
            fileError(file, "particle " + std::to_string(i) + " has type " + std::to_string(s.type[i]) +
                                ", expected 0 (fluid), 1 (boundary) or another non-negative role");
    return s;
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
