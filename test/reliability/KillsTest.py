"""Item 3, atomic output: a run killed with SIGKILL at random moments, again and again, each
kill followed by a restart with startFrom latestTime, always leaves only complete time
directories (every particles.vtu opens with meshio) and a series that lists only complete,
readable files and no temporary names; the newest complete time never goes back (nothing
written is lost, purgeWrite never deletes it); in the end the run completes, with the same
particles as a run that was never killed.

    kills.py [KILLS]    (default 10; PCISPH_KILL_SEED fixes the random moments)"""
import os
import random
import signal
import subprocess
import sys
import tempfile
import time

import ReliabilityCase as R
import particles as P

END = "1"
# Frequent writes and purges, so that kills land inside them too.
CONTROL = dict(endTime=END, writeControl="timeStep", writeInterval="2", purgeWrite="3")


def main():
    kills = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    seed = int(os.environ.get("PCISPH_KILL_SEED", str(int(time.time()))))
    rng = random.Random(seed)
    work = tempfile.mkdtemp(prefix="kills.", dir=os.environ.get("TEST_WORK", None))

    reference = R.make_case(work, "neverKilled", functions=False, **CONTROL)
    ref = R.run(reference)
    if ref.returncode != 0:
        R.fail("the run that is never killed failed", ref)

    case = R.make_case(work, "killed", functions=False, **CONTROL)
    newest = "0"
    survived = inside_write = finished_early = 0
    for k in range(1, kills + 1):
        log = open(os.path.join(case, f"log.{k}"), "w")
        proc = subprocess.Popen(R.solver_command(case), env=R.ENV, stdout=log, stderr=subprocess.STDOUT)
        time.sleep(rng.uniform(0.05, 0.6))
        proc.send_signal(signal.SIGKILL)
        rc = proc.wait()
        log.close()
        with open(os.path.join(case, f"log.{k}")) as f:
            text = f.read()
        if rc == 0:
            finished_early += 1  # the run was through before the kill: it starts over below
        elif f"from {newest}/particles.vtu" not in text and "Starting time loop" in text:
            raise AssertionError(f"kill {k}: the run did not restart from the newest complete time {newest}:\n"
                                 + text[:3000])
        # Only complete time directories, a consistent series.
        times, listed, hidden = P.check_case(case)
        if float(times[-1]) < float(newest):
            raise AssertionError(f"kill {k}: the newest complete time went back from {newest} to {times[-1]}")
        if any(h.startswith(".pcisphFoam-") or ".tmp" in h for h in hidden) or any(
                n.startswith(".") for t in times for n in os.listdir(os.path.join(case, t))):
            inside_write += 1  # killed inside a write or a purge: the restart tidies it
        newest = times[-1]
        survived += 1
        print(f"kill {k}: rc {rc}, {len(times)} complete time directories, newest {newest}"
              + (", hidden leftovers " + " ".join(hidden) if hidden else ""))
        if rc == 0:
            break

    final = R.run(case)
    if final.returncode != 0:
        R.fail("the last run did not complete", final)
    P.main(["check", case, "--final", END])
    dx = P.compare(os.path.join(reference, END, "particles.vtu"), os.path.join(case, END, "particles.vtu"), tol=1e-6)
    print(f"{survived} of {kills} kills survived with nothing lost ({inside_write} inside a write or purge, "
          f"{finished_early} after the run was through; seed {seed}); the completed run equals the one never "
          f"killed within {dx:.3g} m")
    return 0


if __name__ == "__main__":
    sys.exit(main())
