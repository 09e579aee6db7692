// StopSignals: SIGINT/SIGTERM ask a run to finish its step, write and stop (as OpenFOAM's
// writeNow); a second signal stops the process at once.
#pragma once

namespace pcisph {

class StopSignals
{
public:
    /// Installs the handlers for SIGINT and SIGTERM (idempotent).
    static void install();
    /// Whether a first signal arrived since install().
    static bool requested();
    /// The number of the signal that arrived (0 if none).
    static int signalNumber();
};

} // namespace pcisph
