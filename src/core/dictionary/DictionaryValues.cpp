// Typed values of a Dictionary: bool, int, long, double, string, Vec3 and their lists, read
// from an entry's tokens with the file and line of every error, with ranges and word choices.
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <sstream>

#include "core/dictionary/DictionaryData.hpp"

namespace pcisph {

namespace {

// Reads a value from an entry's tokens, naming the entry in every error.
class ValueReader
{
public:
    ValueReader(const DictImpl& d, const DictionaryEntry& e, const std::string& what)
        : d_(d), e_(e), what_(what), t_(e.tokens)
    {
        if (e.isDict) fail("found a dictionary");
        // A dimensioned value: [1 -3 0 0 0 0 0] 1000 or rho0 [1 -3 0 0 0 0 0] 1000
        std::size_t k = 0;
        if (t_.size() > 1 && t_[0].kind == TokenKind::Word && t_[1].isPunct('[')) k = 1;
        if (k < t_.size() && t_[k].isPunct('[')) {
            std::size_t j = k + 1;
            while (j < t_.size() && !t_[j].isPunct(']')) ++j;
            if (j < t_.size()) i_ = j + 1;
        }
    }

    [[noreturn]] void fail(const std::string& found) const
    {
        throw InputError(*e_.file, e_.line, "expected " + what_ + " for '" + scopedKeyword(d_, e_.keyword) + "'",
                         found);
    }
    [[noreturn]] void failFound() const
    {
        std::string found = tokensToText(std::vector<Token>(t_.begin() + std::min(i0(), t_.size()), t_.end()));
        std::string hint = found.empty() ? "found no value" : "found '" + found + "'";
        // A value running over the end of its line usually means a forgotten ';'.
        if (!t_.empty() && t_.back().line > t_.front().line) {
            int lineEnd = t_.front().line;
            for (const auto& t : t_)
                if (t.line == t_.front().line) lineEnd = t.line;
            hint += "; missing ';' at the end of line " + std::to_string(lineEnd) + "?";
        }
        throw InputError(*e_.file, e_.line, "expected " + what_ + " for '" + scopedKeyword(d_, e_.keyword) + "'", hint);
    }
    std::size_t i0() const { return start_; }
    void markStart() { start_ = i_; }

    bool atEnd() const { return i_ >= t_.size(); }
    const Token& peek() const
    {
        if (atEnd()) failFound();
        return t_[i_];
    }
    const Token& next()
    {
        const Token& t = peek();
        ++i_;
        return t;
    }
    void expectPunct(char c)
    {
        if (atEnd() || !t_[i_].isPunct(c)) failFound();
        ++i_;
    }
    void finish() const
    {
        if (!atEnd()) failFound();
    }

    double number()
    {
        const Token& t = next();
        if (t.kind != TokenKind::Number) failFound();
        return std::strtod(t.text.c_str(), nullptr);
    }
    long integer()
    {
        const Token& t = next();
        if (t.kind != TokenKind::Number || !isIntegerText(t.text)) failFound();
        errno = 0;
        const long v = std::strtol(t.text.c_str(), nullptr, 10);
        if (errno == ERANGE) failFound();
        return v;
    }
    std::string word()
    {
        const Token& t = next();
        if (t.kind != TokenKind::Word && t.kind != TokenKind::String && t.kind != TokenKind::Number) failFound();
        return t.text;
    }
    Vec3 vec()
    {
        expectPunct('(');
        Vec3 v;
        v.x = number();
        v.y = number();
        v.z = number();
        expectPunct(')');
        return v;
    }
    template <class F> auto list(F elem) -> std::vector<decltype(elem())>
    {
        std::vector<decltype(elem())> out;
        long count = -1;
        if (!atEnd() && t_[i_].kind == TokenKind::Number) {
            count = integer();
            if (count < 0) failFound();
            if (!atEnd() && t_[i_].isPunct('{')) { // uniform list N{value}
                ++i_;
                const auto v = elem();
                expectPunct('}');
                out.assign(static_cast<std::size_t>(count), v);
                return out;
            }
        }
        expectPunct('(');
        while (!atEnd() && !t_[i_].isPunct(')')) out.push_back(elem());
        expectPunct(')');
        if (count >= 0 && static_cast<long>(out.size()) != count)
            throw InputError(*e_.file, e_.line,
                             "list '" + scopedKeyword(d_, e_.keyword) + "' announces " + std::to_string(count) +
                                 " elements but holds " + std::to_string(out.size()));
        return out;
    }
    std::size_t pos() const { return i_; }

private:
    const DictImpl& d_;
    const DictionaryEntry& e_;
    std::string what_;
    const std::vector<Token>& t_;
    std::size_t i_ = 0;
    std::size_t start_ = 0;
};

template <class T> struct TypeInfo;
template <> struct TypeInfo<bool>
{
    static constexpr const char* what = "a switch (true/false, yes/no, on/off)";
    static bool read(ValueReader& r)
    {
        const Token& t = r.next();
        if (t.kind == TokenKind::Word) {
            static const char* yes[] = {"true", "yes", "on", "y", "t"};
            static const char* no[] = {"false", "no", "off", "n", "f", "none"};
            for (const char* w : yes)
                if (t.text == w) return true;
            for (const char* w : no)
                if (t.text == w) return false;
        }
        r.failFound();
    }
};
template <> struct TypeInfo<int>
{
    static constexpr const char* what = "an integer";
    static int read(ValueReader& r)
    {
        const long v = r.integer();
        if (v < INT_MIN || v > INT_MAX) r.failFound();
        return static_cast<int>(v);
    }
};
template <> struct TypeInfo<long>
{
    static constexpr const char* what = "an integer";
    static long read(ValueReader& r) { return r.integer(); }
};
template <> struct TypeInfo<double>
{
    static constexpr const char* what = "a number";
    static double read(ValueReader& r) { return r.number(); }
};
template <> struct TypeInfo<std::string>
{
    static constexpr const char* what = "a word or a quoted string";
    static std::string read(ValueReader& r) { return r.word(); }
};
template <> struct TypeInfo<Vec3>
{
    static constexpr const char* what = "a vector (x y z)";
    static Vec3 read(ValueReader& r) { return r.vec(); }
};
template <> struct TypeInfo<std::vector<double>>
{
    static constexpr const char* what = "a list of numbers (a b ...)";
    static std::vector<double> read(ValueReader& r)
    {
        return r.list([&] { return r.number(); });
    }
};
template <> struct TypeInfo<std::vector<int>>
{
    static constexpr const char* what = "a list of integers (a b ...)";
    static std::vector<int> read(ValueReader& r)
    {
        return r.list([&] { return TypeInfo<int>::read(r); });
    }
};
template <> struct TypeInfo<std::vector<std::string>>
{
    static constexpr const char* what = "a list of words (a b ...)";
    static std::vector<std::string> read(ValueReader& r)
    {
        return r.list([&] { return r.word(); });
    }
};
template <> struct TypeInfo<std::vector<Vec3>>
{
    static constexpr const char* what = "a list of vectors ((x y z) ...)";
    static std::vector<Vec3> read(ValueReader& r)
    {
        return r.list([&] { return r.vec(); });
    }
};

template <class T> T readValue(const DictImpl& d, const DictionaryEntry& e)
{
    ValueReader r(d, e, TypeInfo<T>::what);
    r.markStart();
    T v = TypeInfo<T>::read(r);
    r.finish();
    return v;
}

// Throws when the keyword is absent because the value before it ran on into it.
void checkSwallowed(const DictImpl& d, const std::string& keyword)
{
    // A keyword swallowed by the value before it ("endTime 10" without ';') is the usual cause.
    for (const auto& other : d.entries) {
        if (other.isDict || other.tokens.empty()) continue;
        const int firstLine = other.tokens.front().line;
        for (const auto& t : other.tokens) {
            if (t.kind == TokenKind::Word && t.text == keyword && t.line > firstLine) {
                int lineEnd = firstLine;
                for (const auto& u : other.tokens)
                    if (u.line < t.line) lineEnd = u.line;
                throw InputError(*d.file, d.line, "missing keyword '" + scopedKeyword(d, keyword) + "'",
                                 "the value of '" + other.keyword +
                                     "' runs on into it: missing ';' at the end of line " + std::to_string(lineEnd) +
                                     "?");
            }
        }
    }
}

const DictionaryEntry& require(const DictImpl& d, const std::string& keyword)
{
    const DictionaryEntry* e = d.find(keyword);
    if (e) return *e;
    checkSwallowed(d, keyword);
    throw InputError(*d.file, d.line, "missing keyword '" + scopedKeyword(d, keyword) + "'");
}

template <class T> std::string show(const T& v)
{
    std::ostringstream os;
    os << v;
    return os.str();
}

} // namespace

template <class T> T Dictionary::get(const std::string& keyword) const
{
    return readValue<T>(*impl_, require(*impl_, keyword));
}

template <class T> T Dictionary::getOrDefault(const std::string& keyword, const T& deflt) const
{
    const DictionaryEntry* e = impl_->find(keyword);
    if (!e) checkSwallowed(*impl_, keyword); // a default must not hide a forgotten ';'
    return e ? readValue<T>(*impl_, *e) : deflt;
}

template <class T> T Dictionary::getInRange(const std::string& keyword, T lo, T hi) const
{
    const T v = get<T>(keyword);
    if (!(v >= lo && v <= hi))
        error(keyword, "'" + scopedKeyword(*impl_, keyword) + "' is " + show(v) + ", out of range [" + show(lo) + ", " +
                           show(hi) + "]");
    return v;
}

template <class T> T Dictionary::getInRangeOrDefault(const std::string& keyword, T lo, T hi, const T& deflt) const
{
    if (!found(keyword)) checkSwallowed(*impl_, keyword);
    return found(keyword) ? getInRange<T>(keyword, lo, hi) : deflt;
}

std::string Dictionary::getWord(const std::string& keyword, const std::vector<std::string>& allowed) const
{
    const std::string v = get<std::string>(keyword);
    if (std::find(allowed.begin(), allowed.end(), v) != allowed.end()) return v;
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    const DictionaryEntry& e = require(*impl_, keyword);
    throw InputError(*e.file, e.line, "unknown " + e.keyword + " '" + v + "'", "expected one of " + list);
}

std::string Dictionary::getWordOrDefault(const std::string& keyword, const std::vector<std::string>& allowed,
                                         const std::string& deflt) const
{
    if (!found(keyword)) checkSwallowed(*impl_, keyword);
    return found(keyword) ? getWord(keyword, allowed) : deflt;
}

std::string Dictionary::valueText(const std::string& keyword) const
{
    const DictionaryEntry& e = require(*impl_, keyword);
    if (e.isDict) {
        const std::string inner = dictContentsText(DictionaryParser::impl(*e.dict));
        return inner.empty() ? "{ }" : "{ " + inner + " }";
    }
    return tokensToText(e.tokens);
}

// clang-format off
#define PCISPH_DICT_TYPES(X) \
    X(bool) X(int) X(long) X(double) X(std::string) X(Vec3) X(std::vector<double>) X(std::vector<int>) \
    X(std::vector<std::string>) X(std::vector<Vec3>)
// clang-format on
#define PCISPH_INSTANTIATE_GET(T)                                                                                      \
    template T Dictionary::get<T>(const std::string&) const;                                                           \
    template T Dictionary::getOrDefault<T>(const std::string&, const T&) const;
PCISPH_DICT_TYPES(PCISPH_INSTANTIATE_GET)
#define PCISPH_INSTANTIATE_RANGE(T)                                                                                    \
    template T Dictionary::getInRange<T>(const std::string&, T, T) const;                                              \
    template T Dictionary::getInRangeOrDefault<T>(const std::string&, T, T, const T&) const;
PCISPH_INSTANTIATE_RANGE(int)
PCISPH_INSTANTIATE_RANGE(long)
PCISPH_INSTANTIATE_RANGE(double)

} // namespace pcisph
