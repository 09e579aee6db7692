// AtomicFile: the whole new file or the old one, no temporary left behind, a failed write a
// WriteError naming the file and the system's reason.
#define BOOST_TEST_MODULE core_AtomicFile
#include <boost/test/unit_test.hpp>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

#include "core/AtomicFile.hpp"
#include "core/error/RunErrors.hpp"

using namespace pcisph;
namespace fs = std::filesystem;

namespace {

struct TempDir
{
    fs::path dir = fs::temp_directory_path() / ("pcisphAtomicFileTest-" + std::to_string(::getpid()));
    TempDir() { fs::create_directories(dir); }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(dir, ec);
    }
};

std::string contents(const fs::path& file)
{
    std::ifstream in(file);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::size_t entries(const fs::path& dir)
{
    std::size_t n = 0;
    for (const auto& e : fs::directory_iterator(dir)) n += !e.path().empty();
    return n;
}

} // namespace

BOOST_AUTO_TEST_CASE(text_replaces_the_file_and_leaves_no_temporary)
{
    TempDir t;
    const fs::path file = t.dir / "sub" / "a.txt";
    writeTextAtomically(file, "one\n");
    writeTextAtomically(file, "two\n");
    BOOST_TEST(contents(file) == "two\n");
    BOOST_TEST(entries(file.parent_path()) == 1u);
}

BOOST_AUTO_TEST_CASE(an_uncommitted_file_leaves_the_old_one)
{
    TempDir t;
    const fs::path file = t.dir / "b.txt";
    writeTextAtomically(file, "old\n");
    {
        AtomicFile atomic(file);
        BOOST_TEST(atomic.temporary().parent_path() == file.parent_path());
        BOOST_TEST(atomic.temporary().filename().string().rfind(".b.txt.tmp", 0) == 0);
        std::ofstream(atomic.temporary()) << "half";
    }
    BOOST_TEST(contents(file) == "old\n");
    BOOST_TEST(entries(t.dir) == 1u);
}

BOOST_AUTO_TEST_CASE(a_failed_write_is_a_write_error_naming_the_file)
{
    TempDir t;
    const fs::path file = t.dir / "missing" / "c.txt";
    try {
        AtomicFile atomic(file, AtomicFile::Folder::mustExist);
        std::ofstream(atomic.temporary()) << "x"; // fails: no folder
        atomic.commit();
        BOOST_FAIL("no error");
    } catch (const WriteError& e) {
        BOOST_TEST(e.path() == file);
        BOOST_TEST(e.errorNumber() == ENOENT);
        BOOST_TEST(std::string(e.what()).find("cannot write " + file.string()) == 0);
    }
    // A regular file where the folder must go.
    std::ofstream(t.dir / "plain") << "x";
    BOOST_CHECK_THROW(writeTextAtomically(t.dir / "plain" / "d.txt", "x"), WriteError);
}

BOOST_AUTO_TEST_CASE(temporaries_of_processes_that_are_gone_are_abandoned)
{
    BOOST_TEST(!AtomicFile::abandonedTemporary(".particles.vtu.tmp" + std::to_string(::getpid()), "particles.vtu"));
    BOOST_TEST(!AtomicFile::abandonedTemporary("particles.vtu", "particles.vtu"));
    BOOST_TEST(!AtomicFile::abandonedTemporary(".particles.vtu.tmp", "particles.vtu"));
    BOOST_TEST(!AtomicFile::abandonedTemporary(".particles.vtu.tmpx1", "particles.vtu"));
    BOOST_TEST(AtomicFile::abandonedTemporary(".particles.vtu.tmp999999999", "particles.vtu"));
}
