"""Item 7, GPU faults without a GPU: -backend cuda where there is no device (or in a binary
built without CUDA) says so, suggests -backend cpu, exits non-zero and leaves the case as it
was; with no -backend the run falls back to the CPU and says why."""
import os
import sys
import tempfile

import ReliabilityCase as R


def listing(case):
    return sorted(os.path.relpath(os.path.join(d, f), case) for d, _, fs in os.walk(case) for f in fs)


def main():
    work = tempfile.mkdtemp(prefix="cuda.", dir=os.environ.get("TEST_WORK", None))
    case = R.make_case(work, "cuda", functions=False, endTime="0.002")
    before = listing(case)
    import subprocess
    out = subprocess.run([os.path.join(R.BIN, "pcisphFoam"), "-case", case, "-backend", "cuda"], env=R.ENV,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, timeout=120)
    if out.returncode == 0:
        if "Backend  : cuda" in out.stdout:
            print("cuda: a device is present here; nothing to check")
            return 0
        R.fail("-backend cuda without a device: exit 0", out)
    why = ("no CUDA device" in out.stderr) or ("built without the CUDA backend" in out.stderr)
    if "-backend cuda" not in out.stderr or not why or "use -backend cpu" not in out.stderr:
        R.fail("-backend cuda: the error does not say why or suggest -backend cpu", out)
    if listing(case) != before:
        raise AssertionError(f"-backend cuda changed the case: {sorted(set(listing(case)) ^ set(before))}")
    line = [l for l in out.stderr.splitlines() if "-backend cuda" in l][0].strip()
    print(f"-backend cuda: exit {out.returncode}, case untouched; {line}")

    # No -backend: the CPU, and the log says why not CUDA where the binary has it.
    out = subprocess.run([os.path.join(R.BIN, "pcisphFoam"), "-case", case], env=R.ENV, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, timeout=120)
    if out.returncode != 0 or "Backend  : cpu" not in out.stdout:
        R.fail("with no -backend the run did not fall back to the CPU", out)
    print("no -backend: " + [l for l in out.stdout.splitlines() if l.startswith("Backend  :")][0])
    return 0


if __name__ == "__main__":
    sys.exit(main())
