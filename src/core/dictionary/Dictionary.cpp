// Dictionary: the tree's public face (construction, keywords, sub-dictionaries), keyword
// checks with suggestions, and edits by keyword.
#include <algorithm>

#include "core/dictionary/DictionaryData.hpp"

namespace pcisph {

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

const Dictionary& Dictionary::subDict(const std::string& keyword) const
{
    const DictionaryEntry* e = impl_->find(keyword);
    if (!e) throw InputError(fileName(), line(), "missing sub-dictionary '" + scopedKeyword(*impl_, keyword) + "'");
    if (!e->isDict)
        throw InputError(*e->file, e->line, "'" + scopedKeyword(*impl_, keyword) + "' must be a dictionary { ... }",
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
        if (e.quoted &&
            std::any_of(known.begin(), known.end(), [&](const std::string& k) { return e.patternMatches(k); }))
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

} // namespace pcisph
