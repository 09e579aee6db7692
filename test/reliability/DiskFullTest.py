"""Item 4, disk full / unwritable case: a write that fails stops the run with a clear error
naming the path and a non-zero exit; the earlier time directories stay intact and listed, and
nothing half-written is left. Three ways to fail: a regular file where the next time
directory must go, a file size limit (RLIMIT_FSIZE, as `ulimit -f`: the solver ignores
SIGXFSZ, so the write returns EFBIG), and, where this process may mount one, a tmpfs that
fills up (ENOSPC). With purgeWrite the last complete time is never deleted for a write that
failed."""
import os
import resource
import shutil
import subprocess
import sys
import tempfile

import ReliabilityCase as R
import particles as P


def check_failed(case, out, path, written, why):
    if out.returncode == 0:
        R.fail(f"{why}: exit 0 after a failed write", out)
    if f"cannot write {path}" not in out.stderr:
        R.fail(f"{why}: the error does not name {path}", out)
    if "the times written before are complete" not in out.stderr:
        R.fail(f"{why}: the error does not say what is safe", out)
    times, listed, hidden = P.check_case(case)
    if times != written or listed != [t + "/particles.vtu" for t in written]:
        raise AssertionError(f"{why}: times {times}, listed {listed}, expected {written}")
    if any(h.startswith(".pcisphFoam-") or ".tmp" in h for h in hidden):
        raise AssertionError(f"{why}: half-written leftovers {hidden}")
    line = [l for l in out.stderr.splitlines() if "cannot write" in l][0]
    print(f"{why}: exit {out.returncode}, {', '.join(written)} intact; {line.strip()}")


def main():
    work = tempfile.mkdtemp(prefix="diskFull.", dir=os.environ.get("TEST_WORK", None))

    # A regular file where the time directory 0.03 must be created.
    case = R.make_case(work, "fileInTheWay", functions=False)
    with open(os.path.join(case, "0.03"), "w") as f:
        f.write("not a time directory\n")
    out = R.run(case)
    check_failed(case, out, os.path.join(case, "0.03", "particles.vtu"), ["0", "0.01", "0.02"], "file in the way")
    if "is not a folder" not in out.stderr:
        R.fail("file in the way: the reason is not given", out)

    # The same with purgeWrite 1: the newest complete time stays when the next write fails.
    case = R.make_case(work, "purge", functions=False, purgeWrite="1")
    with open(os.path.join(case, "0.03"), "w") as f:
        f.write("not a time directory\n")
    out = R.run(case)
    check_failed(case, out, os.path.join(case, "0.03", "particles.vtu"), ["0", "0.02"], "purgeWrite 1")

    # A file size limit below the size of a particle file, for the restart after 0.02.
    case = R.make_case(work, "sizeLimit", functions=False, endTime="0.02")
    first = R.run(case)
    if first.returncode != 0:
        R.fail("the run before the size limit failed", first)
    R.set_entries(os.path.join(case, "system", "controlDict"), {"endTime": "0.05"})
    limit = os.path.getsize(os.path.join(case, "0.02", "particles.vtu")) // 2

    def small_files():
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    out = subprocess.run(R.solver_command(case), env=R.ENV, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, timeout=300, preexec_fn=small_files)
    if out.returncode < 0:
        R.fail(f"size limit: killed by signal {-out.returncode} instead of reporting the failed write", out)
    check_failed(case, out, os.path.join(case, "0.03", "particles.vtu"), ["0", "0.01", "0.02"], "size limit")
    if "File too large" not in out.stderr:
        R.fail("size limit: the reason (File too large) is not given", out)

    # A full file system, where a tmpfs can be mounted (root with CAP_SYS_ADMIN).
    mount = os.path.join(work, "tiny")
    os.makedirs(mount)
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=160k", "tmpfs", mount],
                      stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL).returncode != 0:
        print("disk full: skipped (cannot mount a tmpfs here)")
        return 0
    try:
        source = R.make_case(work, "full", functions=False, endTime="0.5")
        case = os.path.join(mount, "full")
        shutil.copytree(source, case)
        out = R.run(case)
        written = P.time_dirs(case)
        if len(written) < 2:
            R.fail(f"disk full: only {written} written before the disk was full; the test needs one more", out)
        if out.returncode == 0 or "cannot write " + case not in out.stderr:
            R.fail("disk full: no error naming the case", out)
        if "No space left on device" not in out.stderr:
            R.fail("disk full: the reason (No space left on device) is not given", out)
        times, listed, hidden = P.check_case(case)
        if times != written or any(h.startswith(".pcisphFoam-") for h in hidden):
            raise AssertionError(f"disk full: half-written leftovers {hidden}")
        line = [l for l in out.stderr.splitlines() if "cannot write" in l][0]
        print(f"disk full: exit {out.returncode}, {', '.join(times)} intact; {line.strip()}")
    finally:
        subprocess.run(["umount", mount])
    return 0


if __name__ == "__main__":
    sys.exit(main())
