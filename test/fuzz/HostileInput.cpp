// The child-process runner and the file helpers of the hostile-input tests.
#include "HostileInput.hpp"

#include <boost/test/unit_test.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <new>
#include <sstream>
#include <typeinfo>

#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include "VtuSamples.hpp"
#include "core/error/InputError.hpp"

namespace fs = std::filesystem;

namespace pcisph::hostile {

std::string describe(const Outcome& o)
{
    static const char* const names[] = {"returned normally", "InputError",
                                        "another exception", "std::bad_alloc (memory limit)",
                                        "crashed",           "timed out"};
    std::ostringstream s;
    s << names[o.kind];
    if (!o.message.empty()) s << ": " << o.message;
    s << " [" << o.seconds << " s, peak " << o.peakRssMb << " MB]";
    return s.str();
}

Outcome isolated(const std::function<void()>& fn, int seconds, long memoryMb)
{
    int fds[2];
    BOOST_REQUIRE(::pipe(fds) == 0);
    std::fflush(nullptr);
    const auto t0 = std::chrono::steady_clock::now();
    const pid_t pid = ::fork();
    BOOST_REQUIRE(pid >= 0);
    if (pid == 0) {
        ::close(fds[0]);
        // The test framework's handlers would report a crash as its own; the default ends
        // the child by the signal, which the parent names.
        for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGALRM}) std::signal(sig, SIG_DFL);
        rlimit as{rlim_t(memoryMb) << 20, rlim_t(memoryMb) << 20};
        ::setrlimit(RLIMIT_AS, &as);
        ::alarm(unsigned(seconds)); // SIGALRM ends a hang
        char kind = Outcome::returned;
        std::string message;
        try {
            fn();
        } catch (const InputError& e) {
            kind = Outcome::inputError;
            message = e.what();
        } catch (const std::bad_alloc& e) {
            kind = Outcome::badAlloc;
            message = e.what();
        } catch (const std::exception& e) {
            kind = Outcome::otherException;
            message = std::string(typeid(e).name()) + ": " + e.what();
        } catch (...) {
            kind = Outcome::otherException;
            message = "an exception not derived from std::exception";
        }
        std::string out = kind + message;
        for (std::size_t done = 0; done < out.size();) {
            const ssize_t k = ::write(fds[1], out.data() + done, out.size() - done);
            if (k <= 0) break;
            done += std::size_t(k);
        }
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string got;
    char buf[4096];
    for (ssize_t k; (k = ::read(fds[0], buf, sizeof buf)) > 0;) got.append(buf, std::size_t(k));
    ::close(fds[0]);
    int status = 0;
    rusage usage{};
    ::wait4(pid, &status, 0, &usage);
    Outcome o;
    o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    o.peakRssMb = usage.ru_maxrss / 1024;
    if (WIFSIGNALED(status)) {
        const int sig = WTERMSIG(status);
        o.kind = sig == SIGALRM ? Outcome::timedOut : Outcome::crashed;
        o.message = std::string("signal ") + std::to_string(sig) + " (" + strsignal(sig) + ")" +
                    (sig == SIGSEGV ? ": a bad pointer or a stack overflow" : "");
    } else if (got.empty()) {
        o.kind = Outcome::crashed;
        o.message = "the child exited with status " + std::to_string(WEXITSTATUS(status)) + " before reporting";
    } else {
        o.kind = Outcome::Kind(got[0]);
        o.message = got.substr(1);
    }
    return o;
}

void requireInputErrorNaming(const Outcome& o, const std::string& file)
{
    BOOST_TEST_MESSAGE("  " << describe(o));
    BOOST_CHECK_MESSAGE(o.kind == Outcome::inputError, "expected an InputError, got " << describe(o));
    if (o.kind == Outcome::inputError)
        BOOST_CHECK_MESSAGE(o.message.find(file) != std::string::npos,
                            "the message does not name '" << file << "': " << o.message);
}

void requireBoundedMemory(const Outcome& o, long limitMb)
{
    BOOST_CHECK_MESSAGE(o.peakRssMb <= limitMb, "peak memory " << o.peakRssMb << " MB for a small file (limit "
                                                               << limitMb << " MB): " << describe(o));
}

void requireNoFailure(const Outcome& o, const std::string& file)
{
    BOOST_TEST_MESSAGE("  " << describe(o));
    BOOST_CHECK_MESSAGE(o.kind == Outcome::returned || o.kind == Outcome::inputError,
                        "expected success or an InputError, got " << describe(o));
    if (o.kind == Outcome::inputError)
        BOOST_CHECK_MESSAGE(o.message.find(file) != std::string::npos,
                            "the message does not name '" << file << "': " << o.message);
}

fs::path scratch(const std::string& name)
{
    fs::path dir = fs::path(PCISPH_BINARY_DIR) / "test" / "scratch" / "fuzz" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

fs::path writeText(const fs::path& file, const std::string& text)
{
    fs::create_directories(file.parent_path());
    fuzz::writeBytes(file, text);
    return file;
}

} // namespace pcisph::hostile
