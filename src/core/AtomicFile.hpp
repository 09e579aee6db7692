// AtomicFile: a file replaced as a whole or not at all. It is written under a hidden
// temporary name in its own folder (".<name>.tmp<pid>"; a rename within one file system is
// atomic) and renamed onto its name when complete, so that a reader never sees half a file
// and a kill at any moment leaves the old file or the new one.
#pragma once

#include <filesystem>
#include <string>

namespace pcisph {

class AtomicFile
{
public:
    enum class Folder { mustExist, create };
    /// For writing `file`: chooses the temporary name and, with Folder::create, creates
    /// the file's folder (WriteError naming the folder when that fails).
    explicit AtomicFile(std::filesystem::path file, Folder folder = Folder::create);
    /// Removes the temporary file unless commit() renamed it.
    ~AtomicFile();
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// Where the content goes before commit().
    const std::filesystem::path& temporary() const { return temporary_; }
    const std::filesystem::path& file() const { return file_; }

    /// Renames the temporary file onto the file; on failure removes it and throws
    /// WriteError naming the file.
    void commit();

    /// The temporary name of `file`: ".<name>.tmp<pid>" in its folder.
    static std::filesystem::path temporaryName(const std::filesystem::path& file);
    /// Whether `name` (a folder entry) is a temporary name of `fileName` left by a process
    /// that is gone: an interrupted write, never a complete file.
    static bool abandonedTemporary(const std::string& name, const std::string& fileName);

private:
    std::filesystem::path file_, temporary_;
    bool committed_ = false;
};

/// Writes `text` to `file` through an AtomicFile; throws WriteError naming the file when
/// it cannot be written.
void writeTextAtomically(const std::filesystem::path& file, const std::string& text);

/// Flushes a file or a folder to the disk, so that a rename after it never exposes data
/// that is still only in memory (a power cut after the rename keeps complete data).
/// Returns the errno of a failure, 0 on success; folders on file systems that cannot sync
/// them (EINVAL, EROFS) count as success.
int syncToDisk(const std::filesystem::path& path, bool folder);

} // namespace pcisph
