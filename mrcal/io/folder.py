"""Result folders that describe exactly one run: a manifest of what was written, and a lock.

Every file a run writes goes through :mod:`mrcal.io.output`, which reports it to the active
:class:`Manifest`. When a run saves into a folder, the files of the folder's previous manifest
are removed first (never a file mrcal did not write), and the new manifest lists each file with
its size and SHA-256, so ``--resume`` can verify what it reuses. A lock file with the owner's pid
keeps a second run out of a busy folder; a lock whose process is gone is stale and taken over.
"""

import contextlib
import hashlib
import json
import os
import shutil
import socket
import time
from pathlib import Path

from mrcal.errors import ConfigError
from mrcal.io import interrupts

MANIFEST = "manifest.json"
LOCK = ".mrcal.lock"
_recorders = []  # the active manifests, innermost last


def sha256(path):
    """SHA-256 hex digest of the file at ``path``."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def record_written(path):
    """Called by the writers of :mod:`mrcal.io.output` for every file they complete: the
    innermost active manifest whose folder holds the file records it (a nested save, such as a
    stage folder, keeps its own manifest; the outer one records only that manifest)."""
    path = Path(path).resolve()
    for recorder in reversed(_recorders):
        if recorder.folder in path.parents:
            recorder.add(path)
            return


class Manifest:
    """The files written below ``folder`` during one save, relative names to (size, sha256)."""

    def __init__(self, folder):
        self.folder = Path(folder).resolve()
        self.files = {}

    def add(self, path):
        self.files[str(path.relative_to(self.folder))] = path

    def as_dict(self):
        """``{relative name: {"bytes": n, "sha256": hex}}`` of the files that still exist."""
        return {name: {"bytes": path.stat().st_size, "sha256": sha256(path)}
                for name, path in sorted(self.files.items()) if path.exists()}


def read_manifest(folder):
    """The manifest of ``folder`` as a dict, or None when missing or unreadable."""
    try:
        data = json.loads((Path(folder) / MANIFEST).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    files = data.get("files") if isinstance(data, dict) else None
    return data if isinstance(files, dict) else None


def verify(folder):
    """True when every file of ``folder``'s manifest exists with its recorded size and hash."""
    manifest = read_manifest(folder)
    if manifest is None:
        return False
    for name, entry in manifest["files"].items():
        path = Path(folder) / name
        try:
            if path.stat().st_size != entry["bytes"] or sha256(path) != entry["sha256"]:
                return False
        except (OSError, KeyError, TypeError):
            return False
    return True


def remove_previous(folder, nested=True):
    """Remove what an earlier run wrote into ``folder``: the files of its manifest, and the
    temporary files an interrupted write can leave (``.name.XXXX.tmp``). With ``nested``, the
    files of nested saves (sub-folders with a manifest of their own) go too."""
    folder = Path(folder)
    manifest = read_manifest(folder)
    for name in (manifest or {}).get("files", {}):
        path = folder / name
        if path.parent != folder and not nested:
            continue  # a sub-folder's file: its owner decides
        if path.name == MANIFEST and path.parent != folder:
            remove_previous(path.parent)
        if path.is_file() and not path.is_symlink():
            path.unlink()
    for tmp in folder.rglob(".*.tmp*"):  # ours: .name.XXXX.tmp and .stem.tmp.suffix
        tmp.unlink(missing_ok=True)
    (folder / MANIFEST).unlink(missing_ok=True)


def checked_folder(folder, what="folder"):
    """``folder`` as a Path, refused when empty (``Path("")`` would be the current folder)."""
    if not isinstance(folder, (str, os.PathLike)) or not os.fspath(folder):
        raise ConfigError(f"{what}: expected the path of a folder, got {folder!r}")
    return Path(folder)


# the files every save writes (write_run_info, the manifest)
RUN_FILES = ("config.toml", "version.json", MANIFEST)


def check_targets(folder, folders=()):
    """Refuse before the first write: ``folder`` (or a parent) that is not a folder, a file
    name every save writes (:data:`RUN_FILES`) taken by a folder, and any of the sub-folder
    names ``folders`` that exists as something else."""
    folder = Path(folder)
    for path in (folder, *folder.parents):
        if path.exists():
            if not path.is_dir():
                raise ConfigError(f"{folder}: {path} exists and is not a folder")
            break
    for name in RUN_FILES:
        if (folder / name).is_dir():
            raise ConfigError(f"{folder}: {folder / name} is a folder, where the run writes a "
                              "file; remove it or choose another output folder")
    for name in folders:
        if (folder / name).exists() and not (folder / name).is_dir():
            raise ConfigError(f"{folder}: {folder / name} exists and is not a folder; remove "
                              "it or choose another output folder")


@contextlib.contextmanager
def result_folder(folder, nested=True, folders=()):
    """Save into ``folder`` as one run: the previous run's files go first, and a manifest of
    the new ones is written last (a folder without a manifest is an unfinished save).

    ``nested=False`` keeps the nested saves of the previous run (``mrcal run`` decides itself
    which stage folders it reuses); ``folders`` names the sub-folders the save makes, checked
    before anything is written. A save that cannot write (an output name taken by a folder, a
    full disk) removes what it wrote before the error is raised; an interrupted one keeps its
    whole files, for --resume."""
    from mrcal.io.output import write_json

    folder = checked_folder(folder)
    check_targets(folder, folders)
    folder.mkdir(parents=True, exist_ok=True)
    remove_previous(folder, nested)
    manifest = Manifest(folder)
    _recorders.append(manifest)
    try:
        yield folder
    except (OSError, ConfigError):  # a refused target, a full disk: not a stopped computation
        for path in manifest.files.values():
            if path.is_file() and not path.is_symlink():
                path.unlink()
        raise
    finally:
        _recorders.remove(manifest)
    write_json(folder / MANIFEST, {"files": manifest.as_dict()})


def clear_folder(folder):
    """Remove a whole stage folder (it belongs to mrcal: ``run`` made it)."""
    shutil.rmtree(folder, ignore_errors=True)


# ----------------------------------------------------------------------------- locks
# A command locks the whole tree it writes: its folder holds a lock file naming its owner by
# pid, the process's start time (clock ticks since boot, /proc/<pid>/stat), the boot and the
# host, so a pid reused by another program (pid 1 after a reboot in a container) is a stale
# lock. A lock anywhere above or below the folder of a live owner keeps a second command out:
# ``run --out X`` and ``simulate --out X/simulate`` cannot both write. Two commands started at
# the same moment both create their locks, then both look around: the older lock (by the time
# the kernel linked it into its folder, then host and pid) wins, and the younger refuses.


def _process_start(pid):
    """The start time of process ``pid`` in clock ticks since boot, or None (no /proc)."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    try:  # the command name (field 2) may hold spaces and parentheses: split after the last
        return int(text.rsplit(")", 1)[1].split()[19])
    except (IndexError, ValueError):
        return None


def _boot_id():
    try:
        return Path("/proc/sys/kernel/random/boot_id").read_text().strip()
    except OSError:
        return None


def _me():
    return {"pid": os.getpid(), "start": _process_start(os.getpid()), "boot": _boot_id(),
            "host": socket.gethostname(), "since_ns": time.time_ns()}


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except (PermissionError, OverflowError, ValueError):
        return isinstance(pid, int) and pid > 0
    return True


def _owner(path):
    """The owner recorded in the lock file ``path`` (a dict), or None when unreadable. A lock
    of an older mrcal holds only a pid."""
    try:
        text = path.read_text()
    except OSError:
        return None
    try:
        owner = json.loads(text)
    except ValueError:
        return None
    if isinstance(owner, int) and not isinstance(owner, bool):
        owner = {"pid": owner}
    pid = owner.get("pid") if isinstance(owner, dict) else None
    return owner if isinstance(pid, int) and not isinstance(pid, bool) else None


def _is_mrcal(pid):
    try:
        command = Path(f"/proc/{pid}/cmdline").read_bytes()
    except OSError:
        return True  # cannot tell: assume it is
    return b"mrcal" in command


def _live(owner):
    """True when the lock's owner is a running mrcal process (another host's: assumed so)."""
    if owner is None:
        return False
    me = _me()
    if owner.get("host", me["host"]) != me["host"]:
        return True  # cannot look at another machine's processes
    if owner.get("boot") and me["boot"] and owner["boot"] != me["boot"]:
        return False  # written before the last reboot
    pid = owner["pid"]
    if pid == me["pid"] or not _alive(pid):
        return pid == me["pid"]
    if owner.get("start") is not None and _process_start(pid) is not None:
        return owner["start"] == _process_start(pid)
    return _is_mrcal(pid)  # an old lock with a pid only: some other program has it now


def _created_ns(path):
    """When the lock file ``path`` entered its folder: its inode's change time, which the
    kernel sets when the file is linked in (a time no process chooses, so two locks made at
    the same moment are ordered the same way by everyone); None when it is gone."""
    try:
        return path.stat().st_ctime_ns
    except OSError:
        return None


def _older(theirs, their_path, me, my_path):
    """True when the lock ``their_path`` was made before ``my_path`` (ties: by host and pid)."""
    ours, other = _created_ns(my_path), _created_ns(their_path)
    if ours is None or other is None:
        return other is not None
    key = lambda stamp, o: (stamp, str(o.get("host", "")), o.get("pid", 0))  # noqa: E731
    return key(other, theirs) < key(ours, me)


def _describe(owner, path):
    where = f" on {owner['host']}" if owner.get("host") not in (None, socket.gethostname()) \
        else ""
    return f"pid {owner['pid']}{where}, lock {path}"


def _create(path, text):
    """Create the file ``path`` holding ``text`` whole, only if it does not exist (a hard link
    of a complete temporary file: no reader ever sees a half-written lock). False if it
    exists. Held against signals (:func:`mrcal.io.interrupts.whole`): no stray temporary."""
    with interrupts.whole():
        return _create_linked(path, text)


def _create_linked(path, text):
    tmp = path.with_name(f"{path.name}.{os.getpid()}.{time.monotonic_ns()}.tmp")
    try:
        tmp.write_text(text)  # a full disk raises here: nothing is left behind
        try:
            os.link(tmp, path)
            return True
        except FileExistsError:
            return False
        except OSError:  # a file system without hard links: exclusive creation, then the text
            try:
                fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
            except FileExistsError:
                return False
            with os.fdopen(fd, "w") as handle:
                handle.write(text)
            return True
    finally:
        tmp.unlink(missing_ok=True)


TAKEOVER_STALE_S = 10.0  # a takeover takes milliseconds; an older guard was left by a crash


def _remove_stale(path, stale):
    """Remove the stale lock ``path`` if it still holds ``stale``; one process at a time (a
    guard file), so that two commands finding the same stale lock cannot remove each other's
    fresh one."""
    guard = path.with_name(path.name + ".takeover")
    if not _create(guard, f"{os.getpid()}\n"):
        with contextlib.suppress(OSError):
            if time.time() - guard.stat().st_mtime > TAKEOVER_STALE_S:
                guard.unlink()
        return
    try:
        if _owner(path) == stale or (stale is None and _owner(path) is None):
            path.unlink(missing_ok=True)
    finally:
        guard.unlink(missing_ok=True)


def _take(path, me):
    """Create the lock file ``path`` for ``me``; a stale one is taken over. Returns None, or
    the live owner that holds it."""
    text = json.dumps(me) + "\n"
    for _ in range(100):
        if _create(path, text):
            return None
        owner = _owner(path)
        if _live(owner) and owner["pid"] != me["pid"]:
            return owner
        _remove_stale(path, owner)
        time.sleep(0.01)
    raise ConfigError(f"--out {path.parent}: cannot take the lock {path}")


def _other_locks(folder, own):
    """Lock files of the tree of ``folder``: in its parents, and anywhere below it."""
    for parent in folder.parents:
        if (parent / LOCK).is_file():
            yield parent / LOCK
    for root, dirs, files in os.walk(folder):
        if LOCK in files and Path(root, LOCK) != own:
            yield Path(root, LOCK)


@contextlib.contextmanager
def locked(folder):
    """Hold the lock of the tree ``folder`` for one run; a live owner of a lock in the folder,
    a parent or a child is an input error naming its pid."""
    folder = Path(folder).absolute()
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK
    me, taken = _me(), False
    try:
        with interrupts.deferred():  # a lock is taken whole or not at all
            owner, where = _take(path, me), path
            taken = owner is None
            for other in _other_locks(folder, path) if taken else ():
                theirs = _owner(other)
                if _live(theirs) and theirs["pid"] != me["pid"] and \
                        _older(theirs, other, me, path):
                    owner, where = theirs, other
                    break
        if owner is not None:
            raise ConfigError(f"--out {folder}: in use by another mrcal run "
                              f"({_describe(owner, where)}); wait for it or choose another "
                              "--out")
        yield
    finally:
        if taken:
            path.unlink(missing_ok=True)
