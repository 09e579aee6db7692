// BlockParticlesDict: reads system/blockParticlesDict (and the case's rho0, g, hByDp and
// solver) into a BlockSpec, with a message naming file, line and region for bad input.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "core/dictionary/Dictionary.hpp"
#include "geometry/BlockParticles.hpp"

namespace pcisph {

namespace {

namespace fs = std::filesystem;

/// Tokens of a value's text with '(' and ')' as tokens of their own.
std::vector<std::string> tokens(const std::string& text)
{
    std::vector<std::string> out;
    std::string cur;
    auto flush = [&] {
        if (!cur.empty()) out.push_back(cur), cur.clear();
    };
    for (char c : text) {
        if (c == '(' || c == ')') flush(), out.push_back(std::string(1, c));
        else if (std::isspace(static_cast<unsigned char>(c))) flush();
        else cur += c;
    }
    flush();
    return out;
}

bool toNumber(const std::string& s, double& v)
{
    try {
        std::size_t used = 0;
        v = std::stod(s, &used);
        return used == s.size() && std::isfinite(v);
    } catch (const std::exception&) {
        return false;
    }
}

/// Reads "(a b)" or "(a b c)" from tokens at position i; returns the numbers read.
bool readTuple(const std::vector<std::string>& t, std::size_t& i, std::vector<double>& v)
{
    v.clear();
    if (i >= t.size() || t[i] != "(") return false;
    ++i;
    while (i < t.size() && t[i] != ")") {
        double x;
        if (!toNumber(t[i], x)) return false;
        v.push_back(x);
        ++i;
    }
    if (i >= t.size()) return false;
    ++i;
    return true;
}

/// A point: (x y z); in 2D also (x y).
Vec3 readPoint(const Dictionary& d, const std::string& key, int dim)
{
    if (!d.found(key)) d.error(key, "missing keyword '" + key + "'");
    const auto t = tokens(d.valueText(key));
    std::size_t i = 0;
    std::vector<double> v;
    const bool ok = readTuple(t, i, v) && i == t.size() && (v.size() == 3 || (dim == 2 && v.size() == 2));
    if (!ok) d.error(key, "'" + key + "' must be a point " + std::string(dim == 2 ? "(x y) or (x y z)" : "(x y z)"));
    return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

double readPositive(const Dictionary& d, const std::string& key)
{
    const double v = d.get<double>(key);
    if (!(v > 0)) d.error(key, "'" + key + "' must be positive");
    return v;
}

std::vector<PolygonShape::Point2> readVertices(const Dictionary& d, int dim)
{
    if (!d.found("vertices")) d.error("vertices", "missing keyword 'vertices'");
    const auto t = tokens(d.valueText("vertices"));
    std::vector<PolygonShape::Point2> out;
    std::size_t i = 0;
    bool ok = i < t.size() && t[i] == "(";
    if (ok) {
        ++i;
        std::vector<double> v;
        while (ok && i < t.size() && t[i] != ")") {
            ok = readTuple(t, i, v) && (v.size() == 2 || (dim == 2 && v.size() == 3));
            if (ok) out.push_back({v[0], v[1]});
        }
        ok = ok && i + 1 == t.size();
    }
    if (!ok)
        d.error("vertices", "'vertices' must be a list of points ((a b) (a b) ...), in 3D the "
                            "two coordinates in the plane normal to 'axis'");
    return out;
}

Region readRegion(const Dictionary& regions, const std::string& name, const BlockSpec& s, const fs::path& caseDir)
{
    const Dictionary& d = regions.subDict(name);
    Region r;
    r.name = name;
    r.line = regions.lineOf(name);
    const std::string where = "region '" + name + "': ";
    const std::string type = d.getWord("type", {"box", "polygon", "cylinder", "sphere", "stl"});
    const std::string role = d.getWord("role", {"fluid", "boundary"});
    r.role = role == "fluid" ? RegionRole::fluid : RegionRole::boundary;

    std::vector<std::string> known{"type", "role"};
    if (r.role == RegionRole::fluid) {
        known.insert(known.end(), {"U", "initialPressure"});
        if (d.found("U")) r.U = readPoint(d, "U", s.dimension);
        r.hydrostatic = d.getWordOrDefault("initialPressure", {"zero", "hydrostatic"}, "zero") == "hydrostatic";
        if (r.hydrostatic && !s.haveG)
            d.error("initialPressure", where + "initialPressure hydrostatic needs gravity from "
                                               "constant/g, which was not found");
    } else {
        known.insert(known.end(), {"layers", "solid"});
        r.layers = d.getOrDefault<int>("layers", 4);
        if (r.layers < 1) d.error("layers", where + "layers must be at least 1");
        r.solid = d.getWordOrDefault("solid", {"inside", "outside"}, "inside") == "inside" ? SolidSide::inside
                                                                                           : SolidSide::outside;
        if (type == "box") {
            known.push_back("faces");
            if (d.found("faces")) {
                static const std::vector<std::string> faceNames{"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};
                r.faces.fill(false);
                for (const auto& f : d.get<std::vector<std::string>>("faces")) {
                    int k = 0;
                    while (k < 6 && faceNames[k] != f) ++k;
                    if (k == 6 || (s.dimension == 2 && k >= 4))
                        d.error("faces",
                                where + "unknown face '" + f + "'; expected " +
                                    (s.dimension == 2 ? "xmin xmax ymin ymax" : "xmin xmax ymin ymax zmin zmax"));
                    r.faces[k] = true;
                }
                if (std::none_of(r.faces.begin(), r.faces.end(), [](bool b) { return b; }))
                    d.error("faces", where + "'faces' names no wall face");
            }
        }
    }

    try {
        if (type == "box") {
            known.insert(known.end(), {"min", "max"});
            d.checkKeywords(known);
            r.shape = std::make_shared<BoxShape>(readPoint(d, "min", s.dimension), readPoint(d, "max", s.dimension),
                                                 s.dimension);
        } else if (type == "sphere") {
            known.insert(known.end(), {"centre", "radius"});
            d.checkKeywords(known);
            r.shape = std::make_shared<SphereShape>(readPoint(d, "centre", s.dimension), readPositive(d, "radius"),
                                                    s.dimension);
        } else if (type == "cylinder") {
            known.insert(known.end(), {"point1", "point2", "radius"});
            d.checkKeywords(known);
            r.shape = std::make_shared<CylinderShape>(readPoint(d, "point1", s.dimension),
                                                      readPoint(d, "point2", s.dimension), readPositive(d, "radius"),
                                                      s.dimension);
        } else if (type == "polygon") {
            known.insert(known.end(), {"vertices", "axis", "extent"});
            d.checkKeywords(known);
            const auto v = readVertices(d, s.dimension);
            int axis = 2;
            double lo = 0, hi = 0;
            if (s.dimension == 3) {
                const std::string a = d.getWord("axis", {"x", "y", "z"});
                axis = a == "x" ? 0 : (a == "y" ? 1 : 2);
                const auto e = d.get<std::vector<double>>("extent");
                if (e.size() != 2 || !(e[1] > e[0])) d.error("extent", where + "'extent' must be (lo hi) with hi > lo");
                lo = e[0];
                hi = e[1];
            }
            r.shape = std::make_shared<PolygonShape>(v, s.dimension, axis, lo, hi);
        } else { // stl
            known.push_back("file");
            d.checkKeywords(known);
            if (s.dimension != 3) d.error("type", where + "an stl surface needs dimension 3");
            fs::path f = d.get<std::string>("file");
            if (f.is_relative()) f = caseDir / f;
            try {
                r.shape = std::make_shared<StlShape>(f.string());
            } catch (const std::invalid_argument& e) {
                d.error("file", where + e.what());
            }
        }
    } catch (const std::invalid_argument& e) {
        d.error("type", where + e.what());
    }
    return r;
}

Bounds readDomain(const Dictionary& d, int dimension)
{
    const Dictionary& dom = d.subDict("domain");
    dom.checkKeywords({"min", "max"});
    Bounds b{readPoint(dom, "min", dimension), readPoint(dom, "max", dimension)};
    for (int a = 0; a < dimension; ++a)
        if (!(b.max[a] > b.min[a])) dom.error("max", "domain max must be above min");
    return b;
}

} // namespace

std::optional<Bounds> readBlockDomain(const std::string& dictFile)
{
    const Dictionary d = Dictionary::read(dictFile);
    if (!d.found("domain")) return std::nullopt;
    return readDomain(d, d.getOrDefault<int>("dimension", 3) == 2 ? 2 : 3);
}

BlockSpec readBlockSpec(const std::string& caseDirName, const std::string& dictFile)
{
    const fs::path caseDir = caseDirName;
    BlockSpec s;
    fs::path file = dictFile.empty() ? caseDir / "system" / "blockParticlesDict" : fs::path(dictFile);
    if (file.is_relative() && !dictFile.empty()) file = caseDir / file;

    // The case's other dictionaries, each optional.
    const fs::path transport = caseDir / "constant" / "transportProperties";
    if (fs::exists(transport)) {
        const Dictionary t = Dictionary::read(transport);
        s.rho0 = t.get<double>("rho0");
        if (!(s.rho0 > 0)) t.error("rho0", "rho0 must be positive");
    } else {
        s.notes.push_back(transport.string() + " not found: rho0 = 1000 kg/m3");
    }
    const fs::path schemes = caseDir / "system" / "sphSchemes";
    if (fs::exists(schemes)) {
        const Dictionary t = Dictionary::read(schemes);
        s.hByDp = t.getOrDefault<double>("hByDp", 1.15);
        if (!(s.hByDp > 0)) t.error("hByDp", "hByDp must be positive");
    }
    const fs::path solution = caseDir / "system" / "sphSolution";
    if (fs::exists(solution))
        s.wcsph = Dictionary::read(solution).getOrDefault<std::string>("solver", "PCISPH") == "WCSPH";

    const Dictionary d = Dictionary::read(file);
    s.file = d.fileName();
    d.checkKeywords({"dimension", "dp", "origin", "domain", "soundSpeed", "regions"});
    s.dimension = d.get<int>("dimension");
    if (s.dimension != 2 && s.dimension != 3) d.error("dimension", "dimension must be 2 or 3");
    s.g = s.dimension == 2 ? Vec3{0, -9.81, 0} : Vec3{0, 0, -9.81};
    const fs::path gFile = caseDir / "constant" / "g";
    if (fs::exists(gFile)) {
        const Dictionary g = Dictionary::read(gFile);
        s.g = g.get<Vec3>("value");
        s.haveG = true;
    }
    s.dp = d.get<double>("dp");
    if (!(s.dp > 0)) d.error("dp", "dp must be positive");
    if (d.found("origin")) s.origin = readPoint(d, "origin", s.dimension);
    if (s.dimension == 2) s.origin.z = 0;
    s.soundSpeed = d.getOrDefault<double>("soundSpeed", 0.0);
    if (s.soundSpeed < 0) d.error("soundSpeed", "soundSpeed must be positive");
    if (d.found("domain")) s.domain = readDomain(d, s.dimension);
    const Dictionary& regions = d.subDict("regions");
    for (const auto& name : regions.keywords()) {
        if (!regions.isDict(name))
            regions.error(name, "region '" + name + "' must be a dictionary { type ...; role ...; }");
        try {
            s.regions.push_back(readRegion(regions, name, s, caseDir));
        } catch (const InputError& e) {
            // Name the region in messages raised by the typed look-ups too.
            const std::string where = "region '" + name + "': ";
            if (e.message().rfind(where, 0) == 0) throw;
            std::string hint;
            const std::string w = e.what(), head = InputError(e.file(), e.line(), e.message()).what();
            if (w.size() > head.size() + 2 && w.compare(0, head.size(), head) == 0) hint = w.substr(head.size() + 2);
            throw InputError(e.file(), e.line(), where + e.message(), hint);
        }
    }
    if (s.regions.empty()) d.error("regions", "'regions' holds no region");
    return s;
}

} // namespace pcisph
