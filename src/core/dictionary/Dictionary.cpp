// Dictionary: look-ups (plain, pattern, scoped), typed values with the file and line of every
// error, keyword checks with suggestions, and OpenFOAM-style writing.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/dictionary/DictionaryData.hpp"

namespace pcisph {

// ---- entries and the tree ---------------------------------------------------------------

DictionaryEntry::DictionaryEntry(const DictionaryEntry& o)
    : keyword(o.keyword), quoted(o.quoted), file(o.file), line(o.line), isDict(o.isDict),
      tokens(o.tokens), dict(o.dict ? std::make_unique<Dictionary>(*o.dict) : nullptr), span(o.span)
{
}

DictionaryEntry& DictionaryEntry::operator=(const DictionaryEntry& o)
{
    if (this != &o) {
        DictionaryEntry tmp(o);
        *this = std::move(tmp);
    }
    return *this;
}

bool DictionaryEntry::patternMatches(const std::string& name) const
{
    if (!quoted) return false;
    // std::regex recurses: a hostile pattern or a very long name could exhaust the stack.
    if (keyword.size() > 1000 || name.size() > 10000) return false;
    if (!regexTried_) {
        regexTried_ = true;
        // A repeat count {n} or {n,m} over 100 overflows or explodes libstdc++'s regex
        // compiler; no dictionary key needs one, so such a key matches only itself.
        for (std::size_t i = 0; i < keyword.size(); ++i) {
            if (keyword[i] != '{' && keyword[i] != ',') continue;
            std::size_t j = i + 1, digits = 0;
            unsigned long value = 0;
            while (j < keyword.size() && std::isdigit(static_cast<unsigned char>(keyword[j]))) {
                if (++digits <= 6) value = value * 10 + unsigned(keyword[j] - '0');
                ++j;
            }
            if (digits > 3 || value > 100) return false;
        }
        try {
            regex_ = std::make_shared<std::regex>(keyword, std::regex::ECMAScript);
        } catch (const std::regex_error&) {
            regex_.reset(); // not a valid regular expression: matches only itself
        }
    }
    return regex_ && std::regex_match(name, *regex_);
}

DictionaryEntry* DictImpl::findExact(const std::string& keyword)
{
    for (auto& e : entries)
        if (e.keyword == keyword) return &e;
    return nullptr;
}

const DictionaryEntry* DictImpl::findExact(const std::string& keyword) const
{
    for (const auto& e : entries)
        if (e.keyword == keyword) return &e;
    return nullptr;
}

const DictionaryEntry* DictImpl::find(const std::string& keyword, bool patterns) const
{
    if (const DictionaryEntry* e = findExact(keyword)) return e;
    if (!patterns) return nullptr;
    for (auto it = entries.rbegin(); it != entries.rend(); ++it) // the last pattern wins
        if (it->quoted && it->patternMatches(keyword)) return &*it;
    return nullptr;
}

const DictionaryEntry* DictImpl::findRecursive(const std::string& keyword, bool patterns) const
{
    for (const DictImpl* d = this; d; d = d->parent)
        if (const DictionaryEntry* e = d->find(keyword, patterns)) return e;
    return nullptr;
}

const DictImpl* DictImpl::top() const
{
    const DictImpl* d = this;
    while (d->parent) d = d->parent;
    return d;
}

const DictionaryEntry* DictImpl::findScoped(const std::string& s, bool recursive, bool patterns) const
{
    if (s.empty()) return nullptr;
    if (s[0] == ':') return top()->findScoped(s.substr(1), false, patterns);
    // A keyword that itself holds dots or slashes ("p.rgh") is tried first.
    if (const DictionaryEntry* e = recursive ? findRecursive(s, patterns) : find(s, patterns)) return e;
    if (s.find('/') != std::string::npos && s.find('.') != 0) {
        // Slash syntax: a/b, ../a, /a/b
        const DictImpl* d = this;
        std::string rest = s;
        bool firstRecursive = recursive;
        if (rest[0] == '/') {
            d = top();
            rest = rest.substr(1);
            firstRecursive = false;
        }
        std::vector<std::string> parts;
        std::stringstream ss(rest);
        for (std::string p; std::getline(ss, p, '/');)
            if (!p.empty()) parts.push_back(p);
        for (std::size_t k = 0; k < parts.size(); ++k) {
            if (parts[k] == "..") {
                d = d->parent;
                if (!d) return nullptr;
                firstRecursive = false;
                continue;
            }
            if (parts[k] == ".") {
                firstRecursive = false;
                continue;
            }
            const DictionaryEntry* e = firstRecursive ? d->findRecursive(parts[k], patterns) : d->find(parts[k], patterns);
            firstRecursive = false;
            if (!e) return nullptr;
            if (k + 1 == parts.size()) return e;
            if (!e->isDict) return nullptr;
            d = &DictionaryParser::impl(*e->dict);
        }
        return nullptr;
    }
    if (s[0] == '.') {
        // .a is this dictionary's a, ..a its parent's, ...a the grandparent's
        std::size_t k = 0;
        while (k < s.size() && s[k] == '.') ++k;
        const DictImpl* d = this;
        for (std::size_t up = 1; up < k; ++up) {
            d = d->parent;
            if (!d) return nullptr;
        }
        const std::string rest = s.substr(k);
        return rest.empty() ? nullptr : d->findScoped(rest, false, patterns);
    }
    for (std::size_t dot = s.find('.'); dot != std::string::npos; dot = s.find('.', dot + 1)) {
        const std::string head = s.substr(0, dot);
        const DictionaryEntry* e = recursive ? findRecursive(head, patterns) : find(head, patterns);
        if (e && e->isDict) {
            if (const DictionaryEntry* r = DictionaryParser::impl(*e->dict).findScoped(s.substr(dot + 1), false, patterns))
                return r;
        }
    }
    return nullptr;
}

std::string DictImpl::scopedName() const
{
    if (!parent) return scope;
    const std::string up = parent->scopedName();
    return up.empty() ? name : up + "." + name;
}

void relinkChildren(DictImpl& impl)
{
    for (auto& e : impl.entries)
        if (e.dict) DictionaryParser::impl(*e.dict).parent = &impl;
}

// ---- text ---------------------------------------------------------------------------------

namespace {

bool isIntegerText(const std::string& s)
{
    std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
    if (i >= s.size()) return false;
    for (; i < s.size(); ++i)
        if (!std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
}

std::string formatNumber(const std::string& s)
{
    if (isIntegerText(s)) {
        errno = 0;
        const long long v = std::strtoll(s.c_str(), nullptr, 10);
        if (errno == 0 && v >= INT_MIN && v <= INT_MAX) return std::to_string(v); // an OpenFOAM label
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g", std::strtod(s.c_str(), nullptr)); // OpenFOAM's precision 6
    return buf;
}

std::string quote(const std::string& s)
{
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '\\';
        out += c;
    }
    return out + "\"";
}

std::string keywordText(const DictionaryEntry& e) { return e.quoted ? quote(e.keyword) : e.keyword; }

void writeDict(std::ostringstream& os, const DictImpl& d, int indent)
{
    const std::string ind(indent, ' ');
    for (const auto& e : d.entries) {
        const std::string key = keywordText(e);
        if (e.isDict) {
            os << ind << key << '\n' << ind << "{\n";
            writeDict(os, DictionaryParser::impl(*e.dict), indent + 4);
            os << ind << "}\n";
        } else if (e.tokens.empty()) {
            os << ind << key << ";\n";
        } else {
            os << ind << key << std::string(key.size() < 15 ? 16 - key.size() : 1, ' ')
               << tokensToText(e.tokens) << ";\n";
        }
    }
}

} // namespace

std::string tokenToText(const Token& t)
{
    switch (t.kind) {
    case TokenKind::Number: return formatNumber(t.text);
    case TokenKind::String: return quote(t.text);
    case TokenKind::Verbatim: return "#{" + t.text + "#}";
    default: return t.text;
    }
}

std::string tokensToText(const std::vector<Token>& tokens)
{
    std::string s;
    for (const auto& t : tokens) {
        if (!s.empty()) s += ' ';
        s += tokenToText(t);
    }
    return s;
}

std::string dictContentsText(const DictImpl& impl)
{
    std::string s;
    for (const auto& e : impl.entries) {
        if (!s.empty()) s += ' ';
        s += keywordText(e);
        if (e.isDict) {
            const std::string inner = dictContentsText(DictionaryParser::impl(*e.dict));
            s += inner.empty() ? " { }" : " { " + inner + " }";
        } else {
            if (!e.tokens.empty()) s += ' ' + tokensToText(e.tokens);
            s += ';';
        }
    }
    return s;
}

// ---- Dictionary ---------------------------------------------------------------------------

namespace {
const std::shared_ptr<const std::string>& emptyName()
{
    static const auto name = std::make_shared<const std::string>();
    return name;
}
} // namespace

Dictionary::Dictionary() : impl_(std::make_unique<Impl>()) { impl_->file = emptyName(); }
Dictionary::~Dictionary() = default;
Dictionary::Dictionary(Dictionary&&) noexcept = default;
Dictionary& Dictionary::operator=(Dictionary&&) noexcept = default;

Dictionary::Dictionary(const Dictionary& o) : impl_(std::make_unique<Impl>(*o.impl_))
{
    // A copy stands alone: it keeps its scoped name for messages but not the parent link.
    impl_->scope = o.impl_->scopedName();
    impl_->parent = nullptr;
    relinkChildren(*impl_);
}

Dictionary& Dictionary::operator=(const Dictionary& o)
{
    if (this != &o) {
        Dictionary tmp(o);
        impl_ = std::move(tmp.impl_);
    }
    return *this;
}

const std::string& Dictionary::fileName() const { return *impl_->file; }
int Dictionary::line() const { return impl_->line; }
std::string Dictionary::scopedName() const { return impl_->scopedName(); }

std::vector<std::string> Dictionary::keywords() const
{
    std::vector<std::string> k;
    const bool top = !impl_->parent && impl_->scope.empty();
    for (const auto& e : impl_->entries)
        if (!(top && e.keyword == "FoamFile")) k.push_back(e.keyword);
    return k;
}

bool Dictionary::found(const std::string& keyword) const { return impl_->find(keyword) != nullptr; }

bool Dictionary::isDict(const std::string& keyword) const
{
    const DictionaryEntry* e = impl_->find(keyword);
    return e && e->isDict;
}

namespace {
std::string scoped(const DictImpl& d, const std::string& keyword)
{
    const std::string s = d.scopedName();
    return s.empty() ? keyword : s + "." + keyword;
}
} // namespace

const Dictionary& Dictionary::subDict(const std::string& keyword) const
{
    const DictionaryEntry* e = impl_->find(keyword);
    if (!e) throw InputError(fileName(), line(), "missing sub-dictionary '" + scoped(*impl_, keyword) + "'");
    if (!e->isDict)
        throw InputError(*e->file, e->line, "'" + scoped(*impl_, keyword) + "' must be a dictionary { ... }",
                         "found '" + tokensToText(e->tokens) + "'");
    return *e->dict;
}

int Dictionary::lineOf(const std::string& keyword) const
{
    const DictionaryEntry* e = impl_->find(keyword);
    return e ? e->line : 0;
}

bool Dictionary::foundScoped(const std::string& scopedKeyword) const
{
    return impl_->findScoped(scopedKeyword, false) != nullptr;
}

// ---- typed values -------------------------------------------------------------------------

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
        throw InputError(*e_.file, e_.line, "expected " + what_ + " for '" + scoped(d_, e_.keyword) + "'", found);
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
        throw InputError(*e_.file, e_.line, "expected " + what_ + " for '" + scoped(d_, e_.keyword) + "'", hint);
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
                             "list '" + scoped(d_, e_.keyword) + "' announces " + std::to_string(count) +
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
    static std::vector<double> read(ValueReader& r) { return r.list([&] { return r.number(); }); }
};
template <> struct TypeInfo<std::vector<int>>
{
    static constexpr const char* what = "a list of integers (a b ...)";
    static std::vector<int> read(ValueReader& r) { return r.list([&] { return TypeInfo<int>::read(r); }); }
};
template <> struct TypeInfo<std::vector<std::string>>
{
    static constexpr const char* what = "a list of words (a b ...)";
    static std::vector<std::string> read(ValueReader& r) { return r.list([&] { return r.word(); }); }
};
template <> struct TypeInfo<std::vector<Vec3>>
{
    static constexpr const char* what = "a list of vectors ((x y z) ...)";
    static std::vector<Vec3> read(ValueReader& r) { return r.list([&] { return r.vec(); }); }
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
                throw InputError(*d.file, d.line, "missing keyword '" + scoped(d, keyword) + "'",
                                 "the value of '" + other.keyword + "' runs on into it: missing ';' at the end of line " +
                                     std::to_string(lineEnd) + "?");
            }
        }
    }
}

const DictionaryEntry& require(const DictImpl& d, const std::string& keyword)
{
    const DictionaryEntry* e = d.find(keyword);
    if (e) return *e;
    checkSwallowed(d, keyword);
    throw InputError(*d.file, d.line, "missing keyword '" + scoped(d, keyword) + "'");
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
        error(keyword, "'" + scoped(*impl_, keyword) + "' is " + show(v) + ", out of range [" + show(lo) +
                           ", " + show(hi) + "]");
    return v;
}

template <class T>
T Dictionary::getInRangeOrDefault(const std::string& keyword, T lo, T hi, const T& deflt) const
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

#define PCISPH_DICT_TYPES(X)                                                                        \
    X(bool) X(int) X(long) X(double) X(std::string) X(Vec3) X(std::vector<double>) X(std::vector<int>) \
        X(std::vector<std::string>) X(std::vector<Vec3>)
#define PCISPH_INSTANTIATE_GET(T)                                                                   \
    template T Dictionary::get<T>(const std::string&) const;                                        \
    template T Dictionary::getOrDefault<T>(const std::string&, const T&) const;
PCISPH_DICT_TYPES(PCISPH_INSTANTIATE_GET)
#define PCISPH_INSTANTIATE_RANGE(T)                                                                 \
    template T Dictionary::getInRange<T>(const std::string&, T, T) const;                           \
    template T Dictionary::getInRangeOrDefault<T>(const std::string&, T, T, const T&) const;
PCISPH_INSTANTIATE_RANGE(int)
PCISPH_INSTANTIATE_RANGE(long)
PCISPH_INSTANTIATE_RANGE(double)

// ---- checks -------------------------------------------------------------------------------

namespace {
std::size_t editDistance(const std::string& a, const std::string& b)
{
    std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        cur[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (same ? 0 : 1)});
        }
        std::swap(prev, cur);
    }
    return prev[b.size()];
}
} // namespace

void Dictionary::checkKeywords(const std::vector<std::string>& known) const
{
    const bool top = !impl_->parent && impl_->scope.empty();
    for (const auto& e : impl_->entries) {
        if (top && e.keyword == "FoamFile") continue;
        if (std::find(known.begin(), known.end(), e.keyword) != known.end()) continue;
        if (e.quoted && std::any_of(known.begin(), known.end(), [&](const std::string& k) { return e.patternMatches(k); }))
            continue;
        std::string best;
        std::size_t bestDist = std::string::npos;
        for (const auto& k : known) {
            const std::size_t dist = editDistance(e.keyword, k);
            if (dist < bestDist) bestDist = dist, best = k;
        }
        const std::string where = impl_->scopedName();
        const std::string msg = "unknown keyword '" + e.keyword + "'" + (where.empty() ? "" : " (in " + where + ")");
        const std::size_t limit = std::max<std::size_t>(2, e.keyword.size() / 3);
        if (!best.empty() && bestDist <= limit) throw InputError(*e.file, e.line, msg, "did you mean '" + best + "'?");
        std::string list;
        for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
        throw InputError(*e.file, e.line, msg, "expected one of " + list);
    }
}

void Dictionary::error(const std::string& keyword, const std::string& message) const
{
    const DictionaryEntry* e = impl_->find(keyword);
    if (e) throw InputError(*e->file, e->line, message);
    throw InputError(fileName(), line(), message);
}

// ---- editing ------------------------------------------------------------------------------

void Dictionary::set(const std::string& keyword, const std::string& valueText)
{
    const bool needsQuotes = keyword.empty() || keyword.find_first_of(" \t\n\"/;{}") != std::string::npos;
    std::string key = keyword;
    if (needsQuotes) {
        key = "\"";
        for (char c : keyword) key += c == '"' ? std::string("\\\"") : std::string(1, c);
        key += "\"";
    }
    DictionaryReadOptions opts;
    Dictionary parsed = Dictionary::parse(key + " " + valueText + "\n;", "<value of " + keyword + ">", opts);
    DictImpl& p = DictionaryParser::impl(parsed);
    if (p.entries.size() != 1)
        throw InputError("value '" + valueText + "' for '" + keyword + "' is not a single value");
    DictionaryEntry e = std::move(p.entries.front());
    e.keyword = keyword;
    e.quoted = needsQuotes || e.quoted;
    e.file = impl_->file;
    e.line = 0;
    e.span = {};
    if (DictionaryEntry* old = impl_->findExact(keyword)) {
        e.line = old->line;
        *old = std::move(e);
    } else {
        impl_->entries.push_back(std::move(e));
    }
    relinkChildren(*impl_);
    for (auto& x : impl_->entries)
        if (x.dict && x.keyword == keyword) DictionaryParser::impl(*x.dict).name = keyword;
}

void Dictionary::remove(const std::string& keyword)
{
    auto& es = impl_->entries;
    es.erase(std::remove_if(es.begin(), es.end(), [&](const DictionaryEntry& e) { return e.keyword == keyword; }),
             es.end());
}

std::vector<std::string> Dictionary::includedFiles() const { return impl_->includes; }

std::string Dictionary::toString() const
{
    std::ostringstream os;
    writeDict(os, *impl_, 0);
    return os.str();
}

} // namespace pcisph
