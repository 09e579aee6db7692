"""Item 5, numerical failure, one case per kind (NumericalTest.py CASE):
  nan       a step that produces NaN (a step so short that the PCISPH pressure coefficient
            overflows) stops with exit 1, names the particles and keeps the last good state
  nanInput  NaN in the start particles is refused before any step, naming the particle
  lost      a fixed step far too long shoots the water out through the floor: stopped after
            writing the last good state (not a listed write time), the particles named
  retry     with adjustTimeStep, a step that gives NaN is retried with halved steps, a bounded
            number of times, then the run stops at the smallest step with the last good state
  escape    a particle shot out of the open tank is removed and named; every other stays
  overflow  the column slammed into the floor with a fixed step packs particles closer than
            the neighbour list allows: it grows, the log says so with the most crowded ids
  clump     a dense clump in the start particles: the list grows at the start, logged
  overlapAdaptive  overlapping start particles with adjustTimeStep: the density error does
            not depend on dt, so halving dt for it would only make the pressure kicks larger:
            the water must not be shot about at > 5 m/s
Every case ends with the checks of a killed run: only complete times, a consistent series."""
import os
import re
import sys
import tempfile

import numpy as np

import ReliabilityCase as R
import particles as P


def edit_start(case, change):
    path = os.path.join(case, "0", "particles.vtu")
    p = P.read(path)
    change(p)
    P.write(path, p)
    return p


def fluid(p):
    return np.where(p["type"] == 0)[0]


def expect(cond, message, out):
    if not cond:
        R.fail(message, out)


def named(text):
    return re.findall(r"id (\d+) at \(", text)


def case_nan(work):
    case = R.make_case(work, "nan", functions=False, deltaT="1e-25", endTime="1e-23", writeInterval="1e-24")
    out = R.run(case)
    expect(out.returncode == 1, f"exit {out.returncode}, expected 1", out)
    expect("produced NaN or Inf" in out.stderr and named(out.stderr), "the NaN particles are not named", out)
    expect("the last good state is 0/particles.vtu" in out.stderr, "the last good state is not given", out)
    times, _, _ = P.check_case(case)
    expect(times == ["0"], f"times {times} after a failed first step", out)
    return f"NaN in the first step: stopped, {len(named(out.stderr))} particles named, 0/ kept"


def case_nan_input(work):
    case = R.make_case(work, "nanInput", functions=False)
    p = edit_start(case, lambda p: p["U"].__setitem__((fluid(p)[7], 1), np.nan))
    out = R.run(case)
    expect(out.returncode == 1, f"exit {out.returncode}, expected 1", out)
    expect("NaN or Inf in 1 particle" in out.stderr and f"id {p['id'][fluid(p)[7]]} at" in out.stderr,
           "the NaN particle of the start file is not named", out)
    expect("Starting time loop" not in out.stdout, "steps were taken from a NaN start", out)
    return "NaN in the start particles: refused before any step, the particle named"


def case_lost(work):
    case = R.make_case(work, "lost", functions=False, deltaT="0.1", endTime="0.6", writeInterval="0.3")

    def overlap(p):
        for i in fluid(p)[300:320]:
            p["x"][i, 0] += 0.0199  # nearly onto the next particle of the row

    edit_start(case, overlap)
    out = R.run(case)
    expect(out.returncode == 1, f"exit {out.returncode}, expected 1", out)
    expect("out of the domain" in out.stderr and len(named(out.stderr)) >= 5, "the lost particles are not named", out)
    m = re.search(r"the last good state is (\S+)/particles.vtu", out.stderr)
    expect(m is not None, "no last good state", out)
    times, listed, _ = P.check_case(case)
    expect(times[-1] == m.group(1) and listed[-1] == m.group(1) + "/particles.vtu",
           f"the last good state {m.group(1)} is not the newest listed time ({times})", out)
    expect(float(m.group(1)) > 0, "the last good state is the start", out)
    last = P.read(os.path.join(case, m.group(1), "particles.vtu"))
    expect(np.isfinite(last["x"]).all(), "the last good state holds non-finite positions", out)
    return f"water shot out by a huge fixed step: stopped, last good state {m.group(1)} written"


def slam(speed):
    def change(p):
        p["U"][fluid(p), 1] = -speed
    return change


def squeeze(speed):
    """The two halves of the fluid thrown into each other: a crowd inside the fluid."""
    def change(p):
        f = p["type"] == 0
        middle = 0.5 * (p["x"][f, 0].min() + p["x"][f, 0].max())
        left = f & (p["x"][:, 0] < middle)
        right = f & (p["x"][:, 0] >= middle)
        p["U"][left, 0] = speed
        p["U"][right, 0] = -speed
    return change


def case_retry(work):
    # A step that blows up (NaN: the PCISPH pressure coefficient overflows in a step this
    # short) with adjustTimeStep: retried with ever smaller steps, bounded, then stopped.
    case = R.make_case(work, "retry", functions=False, deltaT="1e-25", adjustTimeStep="yes",
                       endTime="1e-23", writeInterval="1e-24")
    out = R.run(case, timeout=120)
    retries = len(re.findall(r"produced NaN or Inf .*retrying with a smaller step", out.stdout))
    expect(retries >= 5, f"{retries} retries with smaller steps, expected several", out)
    expect(out.returncode == 1 and "the smallest step" in out.stderr, "no stop at the smallest step", out)
    expect("the last good state is 0/particles.vtu" in out.stderr and named(out.stderr),
           "the last good state or the particles are not given", out)
    times, _, _ = P.check_case(case)
    expect(times == ["0"], f"times {times}", out)
    return f"NaN with adjustTimeStep: {retries} retries with halved steps, then stopped at the smallest"


def case_escape(work):
    case = R.make_case(work, "escape", functions=False, endTime="0.01")
    shot = {}

    def shoot(p):
        i = fluid(p)[-1]  # from the free surface, straight up through the open top
        p["x"][i] = [0.5, 0.7, 0]
        p["U"][i] = [0, 60, 0]
        shot["id"] = int(p["id"][i])

    start = edit_start(case, shoot)
    out = R.run(case)
    expect(out.returncode == 0, f"exit {out.returncode}", out)
    expect("1 particle left the domain and was removed" in out.stdout, "the removal is not logged", out)
    expect(f"id {shot['id']} at" in out.stdout, "the escaped particle is not named", out)
    end = P.read(os.path.join(case, "0.01", "particles.vtu"))
    expect(sorted(end["id"]) == sorted(set(start["id"]) - {shot["id"]}), "other particles were lost", out)
    P.check_case(case)
    return f"particle {shot['id']} shot out: removed, named, every other kept"


def case_leak(work):
    case = R.make_case(work, "leak", functions=False, endTime="0.01")
    shot = {}

    def shoot(p):
        ids = fluid(p)
        n = int(0.03 * len(ids)) + 1  # 3% of the fluid, above 2%, below the 5% a step may lose
        for k, i in enumerate(ids[-n:]):
            p["x"][i] = [0.05 + 0.02 * k, 0.7, 0]
            p["U"][i] = [0, 60, 0]
        shot["n"], shot["fluid"] = n, len(ids)

    edit_start(case, shoot)
    out = R.run(case)
    expect(out.returncode == 0, f"exit {out.returncode}", out)
    warnings = re.findall(r"Warning: (\d+)% of the fluid has left the domain since the start \((\d+) of (\d+)", out.stdout)
    expect(warnings == [("2", str(shot["n"]), str(shot["fluid"]))],
           f"expected one warning at 2% ({shot['n']} of {shot['fluid']}), got {warnings}", out)
    expect(f"Fluid: {shot['n']} of {shot['fluid']} particles left the domain" in out.stdout,
           "the loss is not in the summary at the end", out)
    return f"{shot['n']} of {shot['fluid']} fluid particles shot out: warned once at 2%, summarised"


def case_inWall(work):
    # A fluid particle between the floor's surface layer and the next: the static layers
    # around it would hold it 18% compressed, and no step would converge again. It is
    # removed, named and counted; the run converges.
    case = R.make_case(work, "inWall", functions=False, endTime="0.01")
    planted = {}

    def plant(p):
        f = fluid(p)
        b = np.where(p["type"] != 0)[0]
        dp = float(np.diff(np.unique(np.round(p["x"][f, 0], 6)))[0])
        floor = b[p["x"][b, 1] < p["x"][f, 1].min()]
        surface = p["x"][floor, 1].max()
        middle = 0.5 * (p["x"][f, 0].min() + p["x"][f, 0].max())
        i = f[-1]  # from the free surface
        p["x"][i] = [middle + 0.5 * dp, surface - 0.5 * dp, 0]
        p["U"][i] = [0, 0, 0]
        planted.update(id=int(p["id"][i]), fluid=len(f))

    start = edit_start(case, plant)
    out = R.run(case)
    expect(out.returncode == 0, f"exit {out.returncode}", out)
    expect("1 fluid particle got inside a wall and was removed" in out.stdout, "the removal is not logged", out)
    expect(f"id {planted['id']} at" in out.stdout, "the particle is not named", out)
    expect(f"Fluid: 1 of {planted['fluid']} particles removed: 0 left the domain, 1 got inside walls"
           in out.stdout, "the removal is not in the summary at the end", out)
    expect("PCISPH: 0 of" in out.stdout and "not converged" not in out.stdout,
           "steps did not converge after the removal", out)
    end = P.read(os.path.join(case, "0.01", "particles.vtu"))
    expect(sorted(end["id"]) == sorted(set(start["id"]) - {planted["id"]}), "other particles were lost", out)
    P.check_case(case)
    return f"particle {planted['id']} inside the floor: removed, named, summarised; every step converged"


def case_overflow(work):
    case = R.make_case(work, "overflow", functions=False, deltaT="0.002", endTime="0.004", writeInterval="0.002")
    edit_start(case, squeeze(40))
    out = R.run(case)
    expect(out.returncode == 0, f"exit {out.returncode}", out)
    m = re.search(r"the neighbour list grew to room for (\d+) neighbours", out.stdout)
    expect(m is not None and "(grown)" in out.stdout, "the growth of the list is not logged", out)
    expect(int(m.group(1)) > 30 and named(out.stdout[out.stdout.index("the neighbour list grew"):]),
           "the most crowded particles are not named", out)
    P.check_case(case)
    return f"list overflow in a step: grown to {m.group(1)} neighbours, logged with ids"


def case_clump(work):
    case = R.make_case(work, "clump", functions=False, endTime="0.001", writeInterval="0.001")
    added = {}

    def clump(p):
        xs = np.array([[0.4 + a * 0.005, 0.6 + b * 0.005, 0] for a in range(12) for b in range(12)])
        m = len(xs)
        first = int(p["id"].max()) + 1
        p["x"] = np.vstack([p["x"], xs])
        p["U"] = np.vstack([p["U"], np.zeros((m, 3))])
        for k, v in (("p", 0), ("rho", 1000), ("type", 0)):
            p[k] = np.concatenate([p[k], np.full(m, v)])
        p["id"] = np.concatenate([p["id"], first + np.arange(m)])
        added["ids"] = range(first, first + m)

    edit_start(case, clump)
    out = R.run(case)
    expect(out.returncode == 0, f"exit {out.returncode}", out)
    m = re.search(r"the list grew at the start from room for (\d+) to (\d+) neighbours", out.stdout)
    expect(m is not None, "the growth at the start is not logged", out)
    ids = [int(i) for i in named(out.stdout[out.stdout.index("the list grew at the start"):])[:3]]
    expect(ids and all(i in added["ids"] for i in ids), f"the named particles {ids} are not of the clump", out)
    P.check_case(case)
    return f"dense clump at the start: list grown from {m.group(1)} to {m.group(2)}, clump particles named"


def case_overlap_adaptive(work):
    case = R.make_case(work, "overlapAdaptive", functions=False, deltaT="0.01", adjustTimeStep="yes",
                       endTime="0.01", writeInterval="0.01")

    def overlap(p):
        for i in fluid(p)[300:320]:
            p["x"][i, 0] += 0.0199

    edit_start(case, overlap)
    out = R.run(case)
    expect(out.returncode == 0, f"exit {out.returncode}", out)
    end = P.read(os.path.join(case, "0.01", "particles.vtu"))
    speed = np.linalg.norm(end["U"][end["type"] == 0], axis=1).max()
    # With a fixed deltaT of 0.005 the same start settles below 1.1 m/s.
    expect(speed < 5, f"overlapping start, adaptive: max |U| {speed:.3g} m/s after 0.01 s", out)
    # The summary at the end counts the steps the log marks as not converged.
    marked = out.stdout.count("(not converged")
    steps = len(re.findall(r"^Time = ", out.stdout, re.M))
    m = re.search(r"^PCISPH: (\d+) of (\d+) steps did not converge", out.stdout, re.M)
    expect(m is not None and (int(m.group(1)), int(m.group(2))) == (marked, steps),
           f"the summary {m.group(0) if m else None!r} does not match the log ({marked} of {steps})", out)
    return f"overlapping start, adaptive: max |U| {speed:.3g} m/s; {marked} of {steps} steps not converged, summarised"


CASES = {"nan": case_nan, "nanInput": case_nan_input, "lost": case_lost, "retry": case_retry,
         "escape": case_escape, "leak": case_leak, "overflow": case_overflow, "clump": case_clump,
         "overlapAdaptive": case_overlap_adaptive, "inWall": case_inWall}


def main(argv):
    names = argv or list(CASES)
    work = tempfile.mkdtemp(prefix="numerical.", dir=os.environ.get("TEST_WORK", None))
    for name in names:
        print(f"{name}: {CASES[name](work)}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
