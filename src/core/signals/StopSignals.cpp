#include "core/signals/StopSignals.hpp"

#include <csignal>
#include <cstdlib>
#include <unistd.h>

namespace pcisph {

namespace {
volatile std::sig_atomic_t stopSignal = 0;

extern "C" void onStopSignal(int sig)
{
    if (stopSignal != 0) {
        // Second signal: stop now. Complete time directories stay complete: files are
        // only ever renamed into place.
        const char msg[] = "\n--> second signal: stopping at once\n";
        ssize_t ignored = ::write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)ignored;
        std::_Exit(128 + sig);
    }
    stopSignal = sig;
}
} // namespace

void StopSignals::install()
{
    struct sigaction sa = {};
    sa.sa_handler = onStopSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

bool StopSignals::requested() { return stopSignal != 0; }
int StopSignals::signalNumber() { return stopSignal; }

} // namespace pcisph
