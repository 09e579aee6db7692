// readParticles: the validating reader of particles.vtu.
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
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>
#include <new>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <vtkCallbackCommand.h>
#include <vtkCellType.h>
#include <vtkCommand.h>
#include <vtkSmartPointer.h>
#include <vtkZLibDataCompressor.h>

#include "io/FileMessages.hpp"
#include "io/VtuData.hpp"
#include "io/VtuXmlHeader.hpp"

namespace fs = std::filesystem;

namespace pcisph {

using namespace io;

namespace {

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
    /// The optional point-data array 'region' and its names in the field data.
    void readRegions(const XmlElement* pointData, const XmlElement* fieldData, ParticleSet& s) const;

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
        const std::uint64_t offset = countAttribute(file_, e, "offset", where,
                                                    std::numeric_limits<std::uint64_t>::max() / 2);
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
        dataError(where, "the block header gives " + std::to_string(blocks) + " blocks of " +
                             std::to_string(blockSize) + " bytes, the last of " + std::to_string(last) + ", expected " +
                             expectedText);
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
        const std::size_t got = inflater_->Uncompress(p, std::size_t(compressed[b]), dst + std::size_t(b * blockSize),
                                                      std::size_t(size));
        if (got != size)
            dataError(where, "compressed block " + std::to_string(b) + " does not inflate to its " +
                                 std::to_string(size) + " bytes (corrupted zlib data)");
    }
}

ArrayData VtuReader::pointArray(const XmlElement* pointData, const char* name, ValueType type, const char* typeName,
                                int components, void* into) const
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

void VtuReader::readRegions(const XmlElement* pointData, const XmlElement* fieldData, ParticleSet& s) const
{
    // The names: field-data values "region:<name>" holding the index of <name>.
    std::vector<std::string> names;
    if (fieldData)
        for (const XmlElement* a : fieldData->childrenNamed("DataArray")) {
            const std::string* name = a->attribute("Name");
            if (!name || name->rfind("region:", 0) != 0) continue;
            const double v = fieldValue(fieldData, name->c_str());
            if (v != std::floor(v) || v < 0 || v >= 1e6)
                error("field-data '" + *name + "' is " + shortestDecimal(v) + ", expected a region index");
            const std::size_t r = std::size_t(v);
            if (names.size() <= r) names.resize(r + 1);
            if (!names[r].empty()) error("two region names with index " + std::to_string(r));
            names[r] = name->substr(7);
        }
    const bool haveArray = array(pointData, "region", "point-data") != nullptr;
    if (!haveArray && names.empty()) return;
    if (!haveArray) error("region names in the field data but no point-data array 'region' (expected Int32)");
    for (std::size_t r = 0; r < names.size(); ++r)
        if (names[r].empty()) error("no region name with index " + std::to_string(r));
    s.region.resize(s.size());
    pointArray(pointData, "region", ValueType::int32, "Int32", 1, s.region.data());
    for (std::size_t i = 0; i < s.size(); ++i)
        if (s.region[i] < 0 || std::size_t(s.region[i]) >= names.size())
            error("particle " + std::to_string(i) + " has region " + std::to_string(s.region[i]) + ", expected 0 to " +
                  std::to_string(int(names.size()) - 1) + " (the region names of the field data)");
    s.regionNames = std::move(names);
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
    if (tuples * comps != 1) error(where + " has " + std::to_string(tuples * comps) + " values, expected one");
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
        const auto arrays = pointsElement ? pointsElement->childrenNamed("DataArray")
                                          : std::vector<const XmlElement*>{};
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
            if (countAttribute(file_, *a, "NumberOfComponents", std::string("cell array '") + name + "'", 1024, &one) !=
                1)
                error(std::string("cell array '") + name + "' has several components, expected 1");
            return a;
        };
        const XmlElement* offsets = cellArray("offsets", true);
        const XmlElement* types = cellArray("types", true);
        const XmlElement* connectivity = cellArray("connectivity", true);
        const ArrayData o = decode(*offsets, "cell array 'offsets'", valueType(*offsets->attribute("type")), n);
        for (std::size_t i = 0; i < n; ++i)
            if (integerAt(o.type, o.data(), i) != std::int64_t(i + 1))
                error("cell " + std::to_string(i) + " ends at offset " +
                      std::to_string(integerAt(o.type, o.data(), i)) + ", expected " + std::to_string(i + 1) +
                      " (one vertex per particle)");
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
    readRegions(pointData, fieldData, s);
    return s;
}

} // namespace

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

} // namespace pcisph
