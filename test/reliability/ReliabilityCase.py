"""Small cases for the reliability tests: the hydrostatic tank of the tutorials (1,800
particles), shortened, with a fixed deltaT unless told otherwise.

    make_case(work, name, **controlDict entries) -> case path (0/particles.vtu made)
    run(case, *args, **popen kwargs) -> CompletedProcess of pcisphFoam -backend cpu
"""
import os
import re
import shutil
import subprocess
import sys

SOURCE = os.environ.get("PCISPH_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "../..")))
BINARY = os.environ.get("PCISPH_BINARY_DIR", os.path.join(SOURCE, "build"))
BIN = os.path.join(BINARY, "bin")
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

# One thread: the result does not depend on it (see pcisphFoam -help) and two engineers'
# worth of tests share two cores without spinning OpenMP threads.
ENV = dict(os.environ, OMP_NUM_THREADS=os.environ.get("PCISPH_TEST_THREADS", "1"), OMP_WAIT_POLICY="passive")

DEFAULTS = {
    "endTime": "0.05",
    "deltaT": "0.001",
    "adjustTimeStep": "no",
    "writeControl": "adjustableRunTime",
    "writeInterval": "0.01",
    "purgeWrite": "0",
}


def set_entries(path, entries):
    """Sets top-level `key value;` entries of a dictionary (appended when absent)."""
    with open(path) as f:
        text = f.read()
    for key, value in entries.items():
        line = f"{key} {value};"
        pattern = re.compile(rf"^{re.escape(key)}\s+[^;]*;", re.M)
        if pattern.search(text):
            text = pattern.sub(line, text, count=1)
        else:
            text += "\n" + line + "\n"
    tmp = path + ".edit"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)  # a running solver re-reads a whole file, never half of one


def make_case(work, name, functions=True, **control):
    case = os.path.join(work, name)
    shutil.rmtree(case, ignore_errors=True)
    os.makedirs(case)
    tutorial = os.path.join(SOURCE, "tutorials", "hydrostaticTank2D")
    for d in ("system", "constant"):
        shutil.copytree(os.path.join(tutorial, d), os.path.join(case, d))
    entries = dict(DEFAULTS)
    entries.update({k: str(v) for k, v in control.items()})
    set_entries(os.path.join(case, "system", "controlDict"), entries)
    if not functions:
        remove_functions(case)
    out = subprocess.run([os.path.join(BIN, "blockParticles"), "-case", case], env=ENV,
                         stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    assert out.returncode == 0, out.stdout
    return case


def remove_functions(case):
    path = os.path.join(case, "system", "controlDict")
    with open(path) as f:
        text = f.read()
    start = text.index("functions")
    depth, i = 0, text.index("{", start)
    while True:
        depth += {"{": 1, "}": -1}.get(text[i], 0)
        if depth == 0:
            break
        i += 1
    with open(path, "w") as f:
        f.write(text[:start] + text[i + 1:])


def solver_command(case, *args):
    return [os.path.join(BIN, "pcisphFoam"), "-case", case, "-backend", "cpu", *args]


def run(case, *args, timeout=300):
    return subprocess.run(solver_command(case, *args), env=ENV, stdout=subprocess.PIPE,
                          stderr=subprocess.PIPE, text=True, timeout=timeout)


def fail(message, *procs):
    for p in procs:
        if p is not None:
            sys.stderr.write(f"---- stdout (tail)\n{p.stdout[-3000:]}\n---- stderr\n{p.stderr[-3000:]}\n")
    raise AssertionError(message)
