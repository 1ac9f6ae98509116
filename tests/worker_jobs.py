"""Job functions for tests/test_worker.py: what a job can do to its process, seen from outside."""

from __future__ import annotations

import gc
import json
import os
import sys
import time

#: Set by :func:`leak`: a second job forked from the same worker must not see the first's value.
STATE = {"value": None}


class Log(list):
    """A job's ``log``: positional files and a named ``resources`` record, as Snakemake's Namedlist."""

    def __init__(self, job, resources):
        super().__init__([job, resources])
        self.resources = resources


class Job:
    """The picklable stand-in of a ``snakemake`` object: output file, logs, params."""

    def __init__(self, out, resources, **params):
        self.output = [out]
        self.log = Log(out + ".log", resources)
        self.params = params


def report(smk) -> None:
    """Write where this job ran and what it saw; print to both streams."""
    print("to stdout", flush=True)
    print("to stderr", file=sys.stderr, flush=True)
    with open(smk.output[0], "w", encoding="utf-8") as out:
        json.dump({"pid": os.getpid(), "ppid": os.getppid(), "cwd": os.getcwd(),
                   "marker": os.environ.get("GAITSTATS_TEST_MARKER"),
                   "modules": sorted(m for m in ("pandas", "scipy.signal", "matplotlib.pyplot") if m in sys.modules),
                   "threads": os.environ.get("OPENBLAS_NUM_THREADS")}, out)


def heap(smk) -> None:
    """Write what this process's garbage collector leaves alone (the permanent generation)."""
    with open(smk.output[0], "w", encoding="utf-8") as out:
        json.dump({"frozen": gc.get_freeze_count(), "enabled": gc.isenabled()}, out)


def leak(smk) -> None:
    """Record the module state this job found, then change it."""
    with open(smk.output[0], "w", encoding="utf-8") as out:
        json.dump({"found": STATE["value"]}, out)
    STATE["value"] = smk.params["value"]


def fail_cleanly(smk) -> None:
    """What job_log does with bad data: a one-line message and status 1."""
    sys.exit("gaitstats: raw/X/subject.yaml, field 'mass_kg': expected a number, found 'heavy'")


def crash(smk) -> None:
    """A bug: a traceback and status 1."""
    raise ValueError("a bug in a job")


def exit_status(smk) -> None:
    sys.exit(smk.params["status"])


def burn(smk) -> None:
    """About ``seconds`` of CPU, so the resource record has something to measure."""
    end = time.process_time() + smk.params["seconds"]
    while time.process_time() < end:
        pass


def wait(smk) -> None:
    """Write this process's pid and sleep: to be interrupted."""
    with open(smk.output[0], "w", encoding="utf-8") as out:
        out.write(str(os.getpid()))
    time.sleep(smk.params["seconds"])


#: Appended to by :func:`warm`'s steps in the worker: what its forks inherit.
WARMED = []


def warm():
    """A warm-up (``worker.WARM_UP``): ``GAITSTATS_TEST_WARM_STEPS`` steps of ``..._STEP_S`` seconds."""
    for step in range(int(os.environ.get("GAITSTATS_TEST_WARM_STEPS", "3"))):
        time.sleep(float(os.environ.get("GAITSTATS_TEST_WARM_STEP_S", "0")))
        WARMED.append(step)
        yield step


def broken_warm():
    """A warm-up whose second step fails."""
    yield 0
    raise OSError("no font file here")


def warmed(smk) -> None:
    """Write the warm-up steps this job's process found done."""
    with open(smk.output[0], "w", encoding="utf-8") as out:
        json.dump({"warmed": WARMED}, out)


def reduced_fonts(smk) -> None:
    """Write the figure fonts this job's process found reduced (gaitstats.figures._fonts), and figure modules."""
    from gaitstats.figures import _fonts

    with open(smk.output[0], "w", encoding="utf-8") as out:
        json.dump({"reduced_fonts": sorted(key[0] for key in _fonts._REDUCED),
                   "modules": sorted(m for m in sys.modules if m.startswith(("gaitstats.figures.", "matplotlib.b")))},
                  out)
