// StopSignals: SIGINT, SIGTERM (and SIGHUP unless ignored, as under nohup) ask a run to
// finish its step, write and stop (as OpenFOAM's writeNow); a second signal stops the
// process at once. Signals that would kill a run on a failed write are ignored instead, so
// the write fails with an error the run reports.
#pragma once

namespace pcisph {

class StopSignals
{
public:
    /// Installs the handlers (idempotent). The first signal prints one line on stderr at
    /// once, so the user knows the run heard it; the run checks requested() after each
    /// step. A second signal exits at once with 128 + its number: time directories written
    /// before stay complete, as files only ever appear by a rename.
    static void install();
    /// Whether a first signal arrived since install().
    static bool requested();
    /// The number of the signal that arrived (0 if none).
    static int signalNumber();
    /// Its name: "SIGINT", "SIGTERM", "SIGHUP" ("" if none).
    static const char* signalName();

    /// Ignores SIGXFSZ (a file size limit, ulimit -f) and SIGPIPE (a closed log pipe): the
    /// write returns EFBIG or EPIPE and the run reports it, instead of dying without
    /// writing anything.
    static void ignoreWriteFailureSignals();
};

} // namespace pcisph
