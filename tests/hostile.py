"""Helpers of tests/test_robustness.py: the command line in a real subprocess, snapshots of a
folder, and batches of cases run a few at a time.

Every case runs ``python -m mrcal`` in its own folder, so a traceback, an exit status or a hang is
the one a user would see. A case that outlives its timeout is killed and recorded as a hang
(status None). The child's address space is capped (``MEMORY_LIMIT``): an unbounded allocation
then fails inside the child with a MemoryError (a traceback, so the case fails) instead of taking
the machine's memory.
"""

import concurrent.futures
import dataclasses
import hashlib
import os
import re
import resource
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# 6 GiB of address space: a quick `mrcal run` needs well under 2 GiB (numba and BLAS included);
# the audit's runaways (5.4 GB mesh, 7.5 GiB Campbell allocation, /dev/zero) exceed it
MEMORY_LIMIT = 6 << 30

# refused cases run in parallel: each is mostly interpreter start-up and imports
WORKERS = max(2, min(4, (os.cpu_count() or 2) + 1))


def environment():
    """The child's environment: this worktree first on the path, a non-interactive backend."""
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT), *filter(None, [env.get("PYTHONPATH")])])
    env["MPLBACKEND"] = "Agg"
    env.pop("PYTHONWARNINGS", None)
    return env


def _limit_memory():
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def command(args):
    return [sys.executable, "-m", "mrcal", *map(os.fsdecode, args)]


@dataclasses.dataclass
class Outcome:
    """What one command did: exit status (None: killed as a hang), streams and wall time."""

    status: object
    out: str
    err: str
    seconds: float

    @property
    def err_lines(self):
        return [line for line in self.err.splitlines() if line.strip()]

    def describe(self):
        return (f"status {self.status} after {self.seconds:.1f} s\n--- stdout\n{self.out[-2000:]}"
                f"\n--- stderr\n{self.err[-4000:]}")


def _text(data):
    if data is None:
        return ""
    return data.decode("utf-8", "replace") if isinstance(data, bytes) else data


def mrcal(args, cwd, timeout=60):
    """Run ``python -m mrcal *args`` in ``cwd``; a run past ``timeout`` s is killed (status None)."""
    start = time.perf_counter()
    try:
        done = subprocess.run(command(args), cwd=cwd, env=environment(), stdin=subprocess.DEVNULL,
                              capture_output=True, timeout=timeout, preexec_fn=_limit_memory)
    except subprocess.TimeoutExpired as hang:
        return Outcome(None, _text(hang.stdout), _text(hang.stderr), time.perf_counter() - start)
    return Outcome(done.returncode, _text(done.stdout), _text(done.stderr),
                   time.perf_counter() - start)


def start(args, cwd):
    """Start ``python -m mrcal *args`` in ``cwd`` without waiting (text pipes, line buffered)."""
    return subprocess.Popen(command(args), cwd=cwd, env=environment(), stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            errors="replace", bufsize=1, preexec_fn=_limit_memory)


def finish(process, timeout=120, started=None):
    """Wait for a started process; kill it as a hang past ``timeout`` s. Returns its Outcome."""
    started = time.perf_counter() if started is None else started
    try:
        out, err = process.communicate(timeout=timeout)
        status = process.returncode
    except subprocess.TimeoutExpired:
        process.kill()
        out, err = process.communicate()
        status = None
    return Outcome(status, out, err, time.perf_counter() - started)


def interrupt(process, sig=signal.SIGINT):
    if process.poll() is None:
        process.send_signal(sig)


def processes_in(folder):
    """Pids of the processes whose working folder is ``folder``: a command's pool workers
    (orphans too, which pgrep -P no longer finds once their parent exited)."""
    found = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                if Path(os.readlink(entry / "cwd")) == Path(folder):
                    found.append(int(entry.name))
            except OSError:
                continue
    return found


# ---------------------------------------------------------------- folder state

def snapshot(folder):
    """``{relative path: (kind, size, mtime_ns, sha256)}`` of everything under ``folder``
    (hidden files included; FIFOs and devices by their metadata only), or None if missing."""
    folder = Path(folder)
    if not folder.exists():
        return None
    state = {}
    for path in sorted(folder.rglob("*")):
        info = path.lstat()
        rel = str(path.relative_to(folder))
        if stat.S_ISREG(info.st_mode):
            digest = hashlib.sha256(path.read_bytes()).hexdigest()
            state[rel] = ("file", info.st_size, info.st_mtime_ns, digest)
        elif stat.S_ISDIR(info.st_mode):
            state[rel] = ("dir",)
        else:
            state[rel] = ("other", stat.S_IFMT(info.st_mode), info.st_mtime_ns)
    return state


def changes(before, after):
    """Paths added, removed or changed between two snapshots, except new empty folders (a
    refused command may make its output folder, but put nothing in it)."""
    before, after = before or {}, after or {}
    added = {p for p in after.keys() - before.keys()
             if not (after[p] == ("dir",) and not any(q.startswith(p + os.sep) for q in after))}
    removed = before.keys() - after.keys()
    changed = {p for p in before.keys() & after.keys() if before[p] != after[p]}
    return sorted(added | removed | changed)


_TEMPORARY = re.compile(r"(\.tmp\b|\.tmp$|^tmp[a-z0-9_]{4,}|\.partial$|~$)", re.IGNORECASE)


def leftovers(folder):
    """Temporary files left under ``folder`` (``*.tmp``, hidden ``.name.*.tmp``, mkstemp names)."""
    folder = Path(folder)
    if not folder.exists():
        return []
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")
                  if _TEMPORARY.search(p.name))


def tracebacks(outcome):
    return "Traceback" in outcome.out or "Traceback" in outcome.err


def old_result(folder, names=("config.toml", "version.json", "summary.json", "case_low.csv",
                              "stage.json", "report.md")):
    """A result folder of an earlier run: files with recognisable content and an old mtime, so
    any rewrite (even with equal bytes) shows in a snapshot."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    for name in names:
        path = folder / name
        path.write_text(f"# earlier run: {name}\n")
        os.utime(path, ns=(1_000_000_000 * 10**9, 1_000_000_000 * 10**9))
    return folder


# ---------------------------------------------------------------- batches

@dataclasses.dataclass(frozen=True)
class Case:
    """One hostile command: its arguments (relative to its own folder), what to prepare there,
    the exit status it must give, and the words its one error line must contain."""

    id: str
    args: tuple
    status: int = 2
    setup: object = None
    words: tuple = ()
    timeout: float = 60.0
    check: object = None  # extra check(folder, outcome) -> list of problems, for valid cases


@dataclasses.dataclass
class Ran:
    case: Case
    folder: Path
    before: dict
    after: dict
    outcome: Outcome


def run_batch(cases, make_folder, workers=WORKERS):
    """Prepare every case in its own folder, run them ``workers`` at a time, snapshot after.
    Returns ``{case id: Ran}``."""
    prepared = []
    for case in cases:
        folder = make_folder(case.id)
        if case.setup is not None:
            case.setup(folder)
        prepared.append((case, folder, snapshot(folder)))

    def one(item):
        case, folder, before = item
        outcome = mrcal(case.args, folder, timeout=case.timeout)
        return Ran(case, folder, before, snapshot(folder), outcome)

    with concurrent.futures.ThreadPoolExecutor(workers) as pool:
        return {ran.case.id: ran for ran in pool.map(one, prepared)}


def selected_cases(request, cases, fixture_name):
    """The cases whose tests pytest will run (after -k and -m), so a narrowed run stays short."""
    wanted = set()
    for item in request.session.items:
        if fixture_name in getattr(item, "fixturenames", ()) and hasattr(item, "callspec"):
            case = item.callspec.params.get("case")
            if isinstance(case, Case):
                wanted.add(case.id)
    return [case for case in cases if case.id in wanted]
