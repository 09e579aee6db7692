// AtomicFile: temporary name, rename, and the flush to the disk before a rename.
#include "core/AtomicFile.hpp"

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "core/error/RunErrors.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

/// Removes a temporary file left by a failed write (never a folder or anything else that
/// happens to carry the name).
void removeTemporary(const fs::path& tmp)
{
    std::error_code ec;
    if (fs::is_regular_file(fs::symlink_status(tmp, ec))) fs::remove(tmp, ec);
}

} // namespace

AtomicFile::AtomicFile(fs::path file, Folder folder) : file_(std::move(file)), temporary_(temporaryName(file_))
{
    const fs::path parent = file_.parent_path();
    if (parent.empty() || folder == Folder::mustExist) return;
    std::error_code ec;
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent))
        throw WriteError(parent, ec ? ec.value() : ENOTDIR, "the folder of " + file_.string());
}

AtomicFile::~AtomicFile()
{
    if (!committed_) removeTemporary(temporary_);
}

void AtomicFile::commit()
{
    std::error_code ec;
    fs::rename(temporary_, file_, ec);
    if (ec) {
        removeTemporary(temporary_);
        throw WriteError(file_, ec.value());
    }
    committed_ = true;
}

fs::path AtomicFile::temporaryName(const fs::path& file)
{
    const fs::path dir = file.parent_path();
    return dir / ("." + file.filename().string() + ".tmp" + std::to_string(::getpid()));
}

bool AtomicFile::abandonedTemporary(const std::string& name, const std::string& fileName)
{
    const std::string prefix = "." + fileName + ".tmp";
    if (name.compare(0, prefix.size(), prefix) != 0 || name.size() == prefix.size()) return false;
    const std::string digits = name.substr(prefix.size());
    if (digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return false;
    const pid_t pid = pid_t(std::atol(digits.c_str()));
    if (pid <= 0 || pid == ::getpid()) return false;
    return ::kill(pid, 0) != 0 && errno == ESRCH;
}

void writeTextAtomically(const fs::path& file, const std::string& text)
{
    AtomicFile atomic(file);
    {
        std::ofstream out(atomic.temporary(), std::ios::binary | std::ios::trunc);
        out << text;
        out.flush();
        if (!out) throw WriteError(file, errno);
    }
    atomic.commit();
}

int syncToDisk(const fs::path& path, bool folder)
{
    const int fd = ::open(path.c_str(), O_RDONLY | (folder ? O_DIRECTORY : 0));
    if (fd < 0) return errno;
    int err = ::fsync(fd) == 0 ? 0 : errno;
    if (folder && (err == EINVAL || err == EROFS)) err = 0;
    ::close(fd);
    return err;
}

} // namespace pcisph
