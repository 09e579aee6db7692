// ParticlePieces: particles.pvtu and its pieces.
#include "io/ParticlePieces.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/AtomicFile.hpp"
#include "core/error/InputError.hpp"
#include "core/error/RunErrors.hpp"
#include "io/ParticleFile.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

/// The pvtu: the arrays as writeParticles writes them, and the pieces.
std::string pvtuText(std::size_t pieces)
{
    std::ostringstream os;
    os << "<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"PUnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
          "  <PUnstructuredGrid GhostLevel=\"0\">\n"
          "    <PPointData>\n"
          "      <PDataArray type=\"Float32\" Name=\"U\" NumberOfComponents=\"3\"/>\n"
          "      <PDataArray type=\"Float32\" Name=\"p\"/>\n"
          "      <PDataArray type=\"Float32\" Name=\"rho\"/>\n"
          "      <PDataArray type=\"Int32\" Name=\"type\"/>\n"
          "      <PDataArray type=\"Int64\" Name=\"id\"/>\n"
          "    </PPointData>\n"
          "    <PPoints>\n"
          "      <PDataArray type=\"Float32\" Name=\"Points\" NumberOfComponents=\"3\"/>\n"
          "    </PPoints>\n";
    for (std::size_t r = 0; r < pieces; ++r) os << "    <Piece Source=\"" << pieceFileName(r) << "\"/>\n";
    os << "  </PUnstructuredGrid>\n</VTKFile>\n";
    return os.str();
}

} // namespace

std::string pieceFileName(std::size_t rank) { return "particles_" + std::to_string(rank) + ".vtu"; }

void writeParticlePiece(const fs::path& dir, std::size_t rank, const ParticleSet& particles, const fs::path& shownAsDir)
{
    const fs::path shown = shownAsDir.empty() ? dir : shownAsDir;
    writeParticles(dir / pieceFileName(rank), particles, 0, shown / pieceFileName(rank));
}

void writePieceIndex(const fs::path& dir, std::size_t pieces, const fs::path& shownAsDir)
{
    const fs::path pvtu = dir / parallelParticleFile;
    try {
        writeTextAtomically(pvtu, pvtuText(pieces));
    } catch (const WriteError& e) {
        throw WriteError((shownAsDir.empty() ? dir : shownAsDir) / parallelParticleFile, e.errorNumber());
    }
}

fs::path particleFileIn(const fs::path& timeDir)
{
    std::error_code ec;
    if (fs::is_regular_file(timeDir / parallelParticleFile, ec)) return timeDir / parallelParticleFile;
    return timeDir / serialParticleFile;
}

bool holdsParticleFile(const fs::path& timeDir)
{
    std::error_code ec;
    return fs::is_regular_file(timeDir / parallelParticleFile, ec) ||
           fs::is_regular_file(timeDir / serialParticleFile, ec);
}

ParticleSet readParticleFile(const fs::path& file)
{
    if (file.extension() != ".pvtu") return readParticles(file);
    std::ifstream in(file);
    if (!in) throw InputError(file.string(), 0, "cannot open the file");
    std::stringstream text;
    text << in.rdbuf();
    const std::string s = text.str();
    if (s.find("PUnstructuredGrid") == std::string::npos)
        throw InputError(file.string(), 0, "not a VTK PUnstructuredGrid file");
    ParticleSet all;
    std::size_t pieces = 0;
    const std::string tag = "Source=\"";
    for (std::size_t at = s.find(tag); at != std::string::npos; at = s.find(tag, at)) {
        at += tag.size();
        const std::size_t end = s.find('"', at);
        if (end == std::string::npos) throw InputError(file.string(), 0, "a Piece Source without its closing quote");
        const std::string source = s.substr(at, end - at);
        if (source.empty() || source.find('/') != std::string::npos)
            throw InputError(file.string(), 0, "a piece '" + source + "' outside the time directory");
        const fs::path piece = file.parent_path() / source;
        if (!fs::exists(piece)) throw InputError(file.string(), 0, "its piece " + source + " is missing");
        ParticleSet ps = readParticles(piece);
        if (pieces == 0) all = std::move(ps);
        else {
            if (ps.dimension != all.dimension || ps.dp != all.dp)
                throw InputError(piece.string(), 0, "another dimension or dp than the first piece's");
            all.append(ps);
        }
        ++pieces;
        at = end;
    }
    if (pieces == 0) throw InputError(file.string(), 0, "names no piece");
    return all;
}

} // namespace pcisph
