// The data of a VTU array as the validating reader sees it: value types, base64 text, the
// bytes of one array (raw or base64), and an array's decoded values.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pcisph::io {

enum class ValueType { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64, unknown };

inline ValueType valueType(const std::string& s)
{
    static const std::pair<const char*, ValueType> names[] = {
        {"Int8", ValueType::int8},      {"UInt8", ValueType::uint8},   {"Int16", ValueType::int16},
        {"UInt16", ValueType::uint16},  {"Int32", ValueType::int32},   {"UInt32", ValueType::uint32},
        {"Int64", ValueType::int64},    {"UInt64", ValueType::uint64}, {"Float32", ValueType::float32},
        {"Float64", ValueType::float64}};
    for (const auto& [name, t] : names)
        if (s == name) return t;
    return ValueType::unknown;
}

inline std::size_t sizeOf(ValueType t)
{
    switch (t) {
    case ValueType::int8:
    case ValueType::uint8: return 1;
    case ValueType::int16:
    case ValueType::uint16: return 2;
    case ValueType::int32:
    case ValueType::uint32:
    case ValueType::float32: return 4;
    case ValueType::int64:
    case ValueType::uint64:
    case ValueType::float64: return 8;
    default: return 0;
    }
}

inline bool isInteger(ValueType t)
{
    return t != ValueType::float32 && t != ValueType::float64 && t != ValueType::unknown;
}

/// Value i of little-endian bytes of type t, as a double / as an integer.
template <class T> inline T load(const unsigned char* p)
{
    T v;
    std::memcpy(&v, p, sizeof v);
    return v;
}

inline double doubleAt(ValueType t, const unsigned char* b, std::size_t i)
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
inline std::int64_t integerAt(ValueType t, const unsigned char* b, std::size_t i)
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
            if (c == '=' && k >= 2) {
                v[k] = 0;
                ++pad;
                continue;
            }
            if (pad || (v[k] = value(c)) < 0) {
                bad_ = true;
                return false;
            }
        }
        const std::uint32_t w = std::uint32_t(v[0]) << 18 | std::uint32_t(v[1]) << 12 | std::uint32_t(v[2]) << 6 |
                                std::uint32_t(v[3]);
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
    DataSource(const unsigned char* begin, const unsigned char* end)
        : raw_(true), p_(begin), end_(end), b64_(nullptr, nullptr)
    {
    }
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
    unsigned char* ptr = nullptr; // the caller's memory, or own's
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

} // namespace pcisph::io
