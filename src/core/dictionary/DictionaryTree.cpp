// The dictionary tree: entries (copies, keyword patterns as regular expressions) and the
// look-ups by exact keyword, pattern, parent chain and OpenFOAM's scoped names.
#include <regex>

#include "core/dictionary/DictionaryData.hpp"

namespace pcisph {

DictionaryEntry::DictionaryEntry(const DictionaryEntry& o)
    : keyword(o.keyword), quoted(o.quoted), file(o.file), line(o.line), isDict(o.isDict), tokens(o.tokens),
      dict(o.dict ? std::make_unique<Dictionary>(*o.dict) : nullptr), span(o.span)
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
            const DictionaryEntry* e = firstRecursive ? d->findRecursive(parts[k], patterns)
                                                      : d->find(parts[k], patterns);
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
            if (const DictionaryEntry* r = DictionaryParser::impl(*e->dict).findScoped(s.substr(dot + 1), false,
                                                                                       patterns))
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

std::string scopedKeyword(const DictImpl& d, const std::string& keyword)
{
    const std::string s = d.scopedName();
    return s.empty() ? keyword : s + "." + keyword;
}

} // namespace pcisph
