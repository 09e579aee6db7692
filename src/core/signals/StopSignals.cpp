#include "core/signals/StopSignals.hpp"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <unistd.h>

namespace pcisph {

namespace {
volatile std::sig_atomic_t stopSignal = 0;

const char* nameOf(int sig)
{
    switch (sig) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "";
    }
}

/// write(2) of a C string: the only output that is safe in a signal handler.
void say(const char* text)
{
    ssize_t ignored = ::write(STDERR_FILENO, text, std::strlen(text));
    (void)ignored;
}

extern "C" void onStopSignal(int sig)
{
    if (stopSignal != 0) {
        // Second signal: stop now. Complete time directories stay complete: files are
        // only ever renamed into place.
        say("\n--> ");
        say(nameOf(sig));
        say(" again: stopping at once, without writing the current time\n");
        std::_Exit(128 + sig);
    }
    stopSignal = sig;
    say("\n--> ");
    say(nameOf(sig));
    say(": finishing the current step, writing it and stopping (a second signal stops at once)\n");
}

void handle(int sig)
{
    struct sigaction sa = {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
}
} // namespace

void StopSignals::install()
{
    handle(SIGINT);
    handle(SIGTERM);
    // nohup ignores SIGHUP so that a closed terminal does not stop the run: keep that.
    struct sigaction old = {};
    if (sigaction(SIGHUP, nullptr, &old) == 0 && old.sa_handler != SIG_IGN) handle(SIGHUP);
}

bool StopSignals::requested() { return stopSignal != 0; }
int StopSignals::signalNumber() { return stopSignal; }
const char* StopSignals::signalName() { return nameOf(stopSignal); }

void StopSignals::ignoreWriteFailureSignals()
{
    std::signal(SIGXFSZ, SIG_IGN);
    std::signal(SIGPIPE, SIG_IGN);
}

} // namespace pcisph
