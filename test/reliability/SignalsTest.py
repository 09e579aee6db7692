"""Item 2, signals: SIGINT and SIGTERM finish the step, write the current time, close the
files and exit 0 with a message; the restart from there ends as the uninterrupted run does. A
second SIGINT stops at once (exit 130) and leaves only complete time directories. stopAt
writeNow set in controlDict during the run (runTimeModifiable) writes and stops with exit 0."""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time

import ReliabilityCase as R
import particles as P


def start(case):
    log = open(os.path.join(case, "log.pcisphFoam"), "w+")
    err = open(os.path.join(case, "log.stderr"), "w+")
    proc = subprocess.Popen(R.solver_command(case), env=R.ENV, stdout=log, stderr=err, text=True)
    return proc, log, err


def wait_for_steps(case, proc, steps, timeout=120):
    """Waits until the log shows `steps` steps (the run is inside its time loop)."""
    t0 = time.time()
    path = os.path.join(case, "log.pcisphFoam")
    while time.time() - t0 < timeout:
        with open(path) as f:
            if f.read().count("\nTime = ") >= steps:
                return
        if proc.poll() is not None:
            raise AssertionError(f"the run ended (exit {proc.returncode}) before {steps} steps")
        time.sleep(0.02)
    raise AssertionError(f"no {steps} steps within {timeout} s")


def finish(proc, log, err, timeout=120):
    rc = proc.wait(timeout=timeout)
    log.seek(0)
    err.seek(0)
    out = subprocess.CompletedProcess(proc.args, rc, log.read(), err.read())
    log.close()
    err.close()
    return out


def stop_by_signal(work, name, sig):
    case = R.make_case(work, name, endTime="5", writeInterval="1")
    proc, log, err = start(case)
    wait_for_steps(case, proc, 15)
    proc.send_signal(sig)
    out = finish(proc, log, err)
    signame = signal.Signals(sig).name
    if out.returncode != 0:
        R.fail(f"{signame}: exit {out.returncode}, expected 0", out)
    if f"{signame}: finishing the current step" not in out.stderr:
        R.fail(f"{signame}: no message when the signal arrived", out)
    m = re.search(rf"{signame}: wrote (\S+)/particles.vtu and stopped", out.stdout)
    if not m or not out.stdout.rstrip().endswith("End"):
        R.fail(f"{signame}: no 'wrote ... and stopped' message and End", out)
    stopped = m.group(1)
    times, listed, hidden = P.check_case(case)
    if times[-1] != stopped or listed[-1] != stopped + "/particles.vtu" or float(stopped) >= 5:
        raise AssertionError(f"{signame}: stopped at {stopped}, newest time {times[-1]}, series ends {listed[-1]}")
    # The probes file was closed with its rows: one row per 10 steps up to the stop.
    probe = os.path.join(case, "postProcessing", "pressureProbes", "0", "p")
    with open(probe) as f:
        last = [l for l in f if not l.startswith("#")][-1]
    if not last.endswith("\n") or float(last.split()[0]) > float(stopped) + 1e-9:
        raise AssertionError(f"{signame}: probe file ends with {last!r}")
    return case, stopped, out


def main():
    work = tempfile.mkdtemp(prefix="signals.", dir=os.environ.get("TEST_WORK", None))

    # SIGINT at an arbitrary step, then a restart to a little later: the same particles as
    # one run straight through.
    case, stopped, _ = stop_by_signal(work, "sigint", signal.SIGINT)
    end = f"{float(stopped) + 0.01:.6g}"
    R.set_entries(os.path.join(case, "system", "controlDict"), {"endTime": end})
    again = R.run(case)
    if again.returncode != 0 or f"from {stopped}/particles.vtu" not in again.stdout:
        R.fail("the restart after SIGINT failed or did not start from the stop", again)
    reference = R.make_case(work, "straight", endTime=end, writeInterval="1")
    ref = R.run(reference)
    if ref.returncode != 0:
        R.fail("the uninterrupted run failed", ref)
    dx = P.compare(os.path.join(reference, end, "particles.vtu"), os.path.join(case, end, "particles.vtu"), tol=1e-6)
    if not os.path.isdir(os.path.join(case, "postProcessing", "pressureProbes", stopped)):
        raise AssertionError(f"no postProcessing/pressureProbes/{stopped}/ after the restart")
    print(f"SIGINT: stopped at {stopped}, written; restart to {end} equals the straight run (within {dx:.3g} m)")

    _, stopped, _ = stop_by_signal(work, "sigterm", signal.SIGTERM)
    print(f"SIGTERM: stopped at {stopped}, written")

    # Two signals: the second, sent once the first was heard, stops at once. Signals sent
    # together merge into one, so the second waits for the first's message; a finer lattice
    # makes the step long enough for it to arrive within the step (retried if it was late).
    case = R.make_case(work, "twice", endTime="5", writeControl="timeStep", writeInterval="1000")
    R.set_entries(os.path.join(case, "system", "blockParticlesDict"), {"dp": "0.01"})
    made = subprocess.run([os.path.join(R.BIN, "blockParticles"), "-case", case], env=R.ENV,
                          stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert made.returncode == 0, made.stdout
    for attempt in range(1, 6):
        proc, log, err = start(case)
        wait_for_steps(case, proc, 3)
        proc.send_signal(signal.SIGINT)
        t0 = time.time()
        while "finishing the current step" not in open(os.path.join(case, "log.stderr")).read():
            if time.time() - t0 > 30:
                raise AssertionError("no message after the first SIGINT")
            time.sleep(0.001)
        proc.send_signal(signal.SIGINT)
        out = finish(proc, log, err)
        if out.returncode == 0:
            continue  # the first signal's write was done before the second came
        if out.returncode != 128 + signal.SIGINT or "again: stopping at once" not in out.stderr:
            R.fail(f"second SIGINT: exit {out.returncode}, expected 130 and a message", out)
        break
    else:
        raise AssertionError("five tries and the second SIGINT never came within the step")
    times, _, _ = P.check_case(case)
    print(f"second SIGINT: exit 130 at once (try {attempt}); {len(times)} complete time directories")

    # stopAt writeNow edited into controlDict while the run goes.
    case = R.make_case(work, "writeNow", endTime="5", writeInterval="1")
    proc, log, err = start(case)
    wait_for_steps(case, proc, 10)
    R.set_entries(os.path.join(case, "system", "controlDict"), {"stopAt": "writeNow"})
    out = finish(proc, log, err)
    m = re.search(r"stopAt writeNow: stopped at (\S+) \(written\)", out.stdout)
    if out.returncode != 0 or "Re-read system/controlDict" not in out.stdout or not m:
        R.fail("stopAt writeNow: no re-read, no stop with a write, or a non-zero exit", out)
    times, listed, _ = P.check_case(case)
    if times[-1] != m.group(1) or listed[-1] != m.group(1) + "/particles.vtu":
        raise AssertionError(f"stopAt writeNow: stopped at {m.group(1)}, newest time {times[-1]}")
    print(f"stopAt writeNow: re-read, wrote {m.group(1)} and stopped")
    return 0


if __name__ == "__main__":
    sys.exit(main())
