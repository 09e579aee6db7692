// A zlib compressor for VTK's XML writer that deflates each block on several threads.
#include "io/ParallelZLibCompressor.hpp"

#include <algorithm>
#include <cstring>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

#include <zlib.h>

namespace pcisph::io {

namespace {

/// VTK's zlib compressor, deflating each block in chunks on several threads, as pigz does:
/// every chunk but the last ends with a sync flush (an empty stored block, byte-aligned), so
/// their raw deflate streams joined make one deflate stream, which one zlib header and the
/// Adler-32 of the whole block (combined from the chunks') make one zlib stream: the block
/// inflates with any zlib, as a single-threaded one does (ParaView, meshio, our reader).
/// Each chunk starts with the 32 kB before it as its dictionary, so the file is hardly any
/// larger. zlib's deflate is most of the time of writing a file.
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
            if (dictionary > 0 && deflateSetDictionary(&z, in + offset - dictionary, uInt(dictionary)) != Z_OK) {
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
        for (std::size_t k = 1; k < chunks.size() && onThisThread == chunks.size(); ++k) {
            try {
                helpers.emplace_back(deflateChunk, k);
            } catch (const std::system_error&) {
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
        for (std::size_t k = 0; k < parts.size(); ++k) {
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

} // namespace

vtkSmartPointer<vtkZLibDataCompressor> makeParallelZLibCompressor(int threads)
{
    auto compressor = vtkSmartPointer<ParallelZLibCompressor>::Take(ParallelZLibCompressor::New());
    compressor->setThreads(threads);
    return compressor;
}

int compressionThreadsFor(int requested)
{
    if (requested > 0) return requested;
    const unsigned hw = std::thread::hardware_concurrency();
    return int(std::clamp<unsigned>(hw / 2, 1, 8));
}

} // namespace pcisph::io
