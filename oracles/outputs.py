"""Writing outputs: the one writer of every file and folder the tools produce.

Every output path (``--out``, ``--witness-dir``, ``--html``, ``--plot``, certificates, figures) goes
through this module, which follows one set of rules, checked before any work starts
(:func:`check_output`, :func:`check_folder`) and again when writing:

* a path that does not exist is **created atomically**: a temporary file in the same folder, written,
  flushed to disk, then renamed into place -- an interrupted or failed write (a full disk) leaves
  nothing behind and the old file, if any, whole.  A new file's mode follows the umask
  (``0666 & ~umask``); a regular file that is replaced keeps its permission bits;
* a **symlink is followed**: its target is written (atomically, if it is a regular file or absent
  in an existing folder), the link itself is never replaced; a link whose target folder is missing
  is refused.  Files we name inside a folder of ours (a witness folder) are written with
  ``follow_symlinks=False``: a link, a device or a FIFO there is refused;
* a **character device or FIFO** (``/dev/null``, ``/dev/stdout``, a named pipe) is written through:
  opened for writing and written, never renamed over.  A FIFO that no process reads is refused at
  once (the open does not block), and so are block devices, sockets and folders;
* **temporary files and folders** are registered while they exist and removed on every exit path:
  an exception, ``KeyboardInterrupt``, and ``SIGTERM`` once :func:`install_signal_handlers` is in
  place (the ``ltf`` command line installs it: the handler removes them and raises
  :class:`Terminated`, so the command exits with status 143 and one line).

:class:`OutputSet` writes several outputs as one unit (a report and its witness folder): every file
is written under a temporary name first; only when all of them are written are they renamed into
place, with interrupts held back for those few renames.  A write that fails (a full disk) leaves
every previous output as it was.

A refused path raises :class:`OutputError` (a ``ValueError``) naming the argument and the path, so
a command prints one line and exits 2.  This module imports nothing of the project (a leaf).
"""

from __future__ import annotations

import contextlib
import ctypes
import errno
import os
import shutil
import signal
import stat
import tempfile
import threading
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = [
    "OutputError",
    "Terminated",
    "OutputSet",
    "check_output",
    "check_folder",
    "stat_output",
    "write_output",
    "new_folder",
    "replace_folder",
    "remove_folder",
    "temporary_folder",
    "install_signal_handlers",
    "restore_signal_handlers",
    "remove_temporaries",
    "signals_held",
    "file_mode",
]


class OutputError(ValueError):
    """An output path that cannot be written as asked (the message names the argument and the path)."""


class Terminated(BaseException):
    """SIGTERM (or SIGHUP) arrived: raised by the handler of :func:`install_signal_handlers` after the
    temporary files were removed.  Like ``KeyboardInterrupt`` it is not an ``Exception``, so no check
    swallows it."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


# ---- temporaries: registered while they exist, removed on every exit path --------------------------------
_TEMPS: dict[str, int] = {}  # path -> pid of the process that made it (a forked worker never removes them)
_LOCK = threading.Lock()


def _register(path: str) -> None:
    with _LOCK:
        _TEMPS[path] = os.getpid()


def _unregister(path: str) -> None:
    with _LOCK:
        _TEMPS.pop(path, None)


def _remove(path: str) -> None:
    try:
        if os.path.isdir(path) and not os.path.islink(path):
            shutil.rmtree(path, ignore_errors=True)
        else:
            os.unlink(path)
    except OSError:
        pass


def remove_temporaries() -> None:
    """Remove every temporary file and folder this process registered and still holds."""
    with _LOCK:
        mine = [p for p, pid in _TEMPS.items() if pid == os.getpid()]
        for p in mine:
            _TEMPS.pop(p, None)
    for p in mine:
        _remove(p)


def _on_terminate(signum: int, frame: object) -> None:
    with signals_held():
        remove_temporaries()
    raise Terminated(signum)


def install_signal_handlers() -> dict[int, Any]:
    """SIGTERM and SIGHUP remove this process's temporary files and raise :class:`Terminated` (only
    from the main thread, and only where the default handler was in place).  Returns the handlers
    replaced (give them to :func:`restore_signal_handlers`)."""
    old: dict[int, Any] = {}
    if threading.current_thread() is not threading.main_thread():
        return old
    for name in ("SIGTERM", "SIGHUP"):
        s = getattr(signal, name, None)
        if s is not None and signal.getsignal(s) in (signal.SIG_DFL, None):
            old[s] = signal.signal(s, _on_terminate)
    return old


def restore_signal_handlers(old: dict[int, Any]) -> None:
    """Put back the handlers :func:`install_signal_handlers` replaced."""
    for s, h in old.items():
        signal.signal(s, h)


_HELD = tuple(getattr(signal, n) for n in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, n))


@contextlib.contextmanager
def signals_held() -> Iterator[None]:
    """Hold back SIGINT, SIGTERM and SIGHUP for a few system calls that must not be separated (they
    are delivered when the block ends)."""
    main = threading.current_thread() is threading.main_thread() and hasattr(signal, "pthread_sigmask")
    old = signal.pthread_sigmask(signal.SIG_BLOCK, _HELD) if main else None
    try:
        yield
    finally:
        if old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)


# ---- modes ----------------------------------------------------------------------------------------------------
def _umask() -> int:
    try:
        with open("/proc/self/status", encoding="ascii", errors="replace") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError, IndexError):
        pass
    with _LOCK:
        m = os.umask(0o022)
        os.umask(m)
    return m


def file_mode(*, folder: bool = False) -> int:
    """The mode of a new file (``0666 & ~umask``) or folder (``0777 & ~umask``)."""
    return (0o777 if folder else 0o666) & ~_umask()


# ---- what a path is -------------------------------------------------------------------------------------------
_KINDS = (
    (stat.S_ISDIR, "a folder"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISREG, "a regular file"),
)


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "not a regular file")


def _through_proc(path: str) -> bool:
    """Whether the chain of symlinks from ``path`` passes through ``/proc`` (``/dev/stdout`` ->
    ``/proc/self/fd/1``): such a path names an open file of a process, written through."""
    p = os.path.abspath(path)
    for _ in range(40):
        if p.startswith("/proc/"):
            return True
        try:
            target = os.readlink(p)
        except OSError:
            return False
        p = os.path.normpath(os.path.join(os.path.dirname(p), target))
    return False


def stat_output(path: str | Path, *, what: str, follow_symlinks: bool = True) -> os.stat_result | None:
    """``os.stat`` (``os.lstat`` without ``follow_symlinks``) of an output path: None when it does not
    exist, :class:`OutputError` naming ``what`` when it cannot be examined."""
    try:
        return os.stat(path) if follow_symlinks else os.lstat(path)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise OutputError(f"{what} {os.fspath(path)}: {exc.strerror or exc}") from None


@dataclass(frozen=True)
class _Target:
    """Where a write goes: ``how`` is ``"atomic"`` (``path`` is the file to create or replace, a
    link's target when it was given a link) or ``"through"`` (open and write ``path``)."""

    given: str
    path: Path
    how: str
    mode: int | None  # the permission bits to give the file (None: the umask's)
    fifo: bool = False


def _target(path: str | Path, what: str, *, follow_symlinks: bool = True) -> _Target:
    given = os.fspath(path)
    if not given:
        raise OutputError(f"{what}: an empty path")
    if "\0" in given:
        raise OutputError(f"{what} {given!r}: the path holds a NUL character")
    lst = stat_output(given, what=what, follow_symlinks=False)
    if lst is not None and stat.S_ISLNK(lst.st_mode) and not follow_symlinks:
        raise OutputError(f"{what} {given}: a symlink where a file of ours belongs; remove it first")
    st = stat_output(given, what=what)
    if st is None:
        real = Path(os.path.realpath(given)) if lst is not None else Path(given)
        if not real.parent.is_dir():
            where = "the folder of the symlink's target" if lst is not None else "the folder"
            raise OutputError(f"{what} {given}: {where} {str(real.parent)!r} does not exist")
        return _Target(given, real, "atomic", None)
    mode = st.st_mode
    if stat.S_ISREG(mode):
        if lst is not None and stat.S_ISLNK(lst.st_mode):
            if _through_proc(given):
                return _Target(given, Path(given), "through", None)
            return _Target(given, Path(os.path.realpath(given)), "atomic", stat.S_IMODE(mode))
        return _Target(given, Path(given), "atomic", stat.S_IMODE(mode))
    if (stat.S_ISCHR(mode) or stat.S_ISFIFO(mode)) and not follow_symlinks:
        raise OutputError(f"{what} {given}: is {_kind(mode)} where a file of ours belongs; remove it first")
    if stat.S_ISCHR(mode) or stat.S_ISFIFO(mode):
        return _Target(given, Path(given), "through", None, fifo=stat.S_ISFIFO(mode))
    raise OutputError(f"{what} {given}: is {_kind(mode)}; give a file name")


def _writable_folder(d: Path, what: str, given: str) -> None:
    """Prove the folder ``d`` writable now (a temporary file made and removed)."""
    with signals_held():  # never left behind by an interrupt
        try:
            fd, tmp = tempfile.mkstemp(prefix=".ltf-write-test-", dir=d)
        except OSError as exc:
            raise OutputError(f"{what} {given}: folder {str(d)!r} not writable ({exc.strerror or exc})") from None
        os.close(fd)
        os.unlink(tmp)


#: FIFOs opened by :func:`check_output` (so their reader stays attached until the output is written)
_OPEN_FIFOS: dict[str, int] = {}


def check_output(path: str | Path, *, what: str = "--out", follow_symlinks: bool = True) -> None:
    """Check before the work that ``path`` can be written by :func:`write_output` (raises
    :class:`OutputError` with one line: a folder, a block device, a socket, a missing or unwritable
    folder, a FIFO that no process reads).  A FIFO is opened here and held open until it is written,
    so its reader waits for the output instead of seeing an end of file."""
    t = _target(path, what, follow_symlinks=follow_symlinks)
    if t.how == "atomic":
        _writable_folder(t.path.parent if str(t.path.parent) else Path("."), what, t.given)
    elif t.fifo and str(t.path) not in _OPEN_FIFOS:
        _OPEN_FIFOS[str(t.path)] = _open_through(t, what)


def check_folder(path: str | Path, *, what: str, create: bool = True) -> Path:
    """Check (before the work) that ``path`` is a folder we may write files into, creating it (and its
    parents, modes from the umask) when ``create``; a symlink to a folder is followed.  Returns the
    path.  Raises :class:`OutputError` with one line."""
    p = Path(path)
    given = os.fspath(path)
    if not given or "\0" in given:
        raise OutputError(f"{what} {given!r}: not a folder name")
    st = stat_output(p, what=what)
    if st is None:
        if os.path.islink(p):
            raise OutputError(f"{what} {given}: a symlink to a folder that does not exist")
        if not create:
            raise OutputError(f"{what} {given}: no such folder")
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise OutputError(f"{what} {given}: cannot create the folder ({exc.strerror or exc})") from None
    elif not stat.S_ISDIR(st.st_mode):
        raise OutputError(f"{what} {given}: is {_kind(st.st_mode)}, not a folder")
    _writable_folder(p, what, given)
    return p


# ---- writing ----------------------------------------------------------------------------------------------------
def _bytes(data: str | bytes) -> bytes:
    return data.encode("utf-8") if isinstance(data, str) else bytes(data)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        view = view[n:]


def _open_through(t: _Target, what: str) -> int:
    flags = os.O_WRONLY | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOCTTY", 0)
    if t.fifo:
        flags |= os.O_NONBLOCK
    elif not stat.S_ISCHR(os.stat(t.path).st_mode):
        flags |= os.O_TRUNC  # /dev/stdout redirected to a file: write it from the start
    try:
        fd = os.open(t.path, flags)
    except OSError as exc:
        if exc.errno == errno.ENXIO and t.fifo:
            raise OutputError(f"{what} {t.given}: a FIFO that no process is reading; nothing written") from None
        raise OutputError(f"{what} {t.given}: cannot open for writing ({exc.strerror or exc})") from None
    if t.fifo:
        os.set_blocking(fd, True)
    return fd


def _stage(t: _Target, data: bytes) -> str:
    """Write ``data`` to a registered temporary file beside ``t.path``, flushed to disk and given
    its mode; return its name (the caller renames or removes it)."""
    with signals_held():  # made and registered with no interrupt in between
        fd, tmp = tempfile.mkstemp(prefix=f".{t.path.name}.", suffix=".tmp", dir=t.path.parent)
        _register(tmp)
    try:
        try:
            _write_all(fd, data)
            os.fsync(fd)
            os.fchmod(fd, t.mode if t.mode is not None else file_mode())
        finally:
            os.close(fd)
    except BaseException:
        _remove(tmp)
        _unregister(tmp)
        raise
    return tmp


def _still_replaceable(t: _Target, what: str) -> None:
    """Right before a rename: the target is still absent or a regular file (never rename over a device,
    FIFO, socket or folder that appeared since the check)."""
    try:
        st = os.lstat(t.path)
    except FileNotFoundError:
        return
    if not stat.S_ISREG(st.st_mode):
        raise OutputError(f"{what} {t.given}: became {_kind(st.st_mode)} during the run; nothing replaced")


def write_output(path: str | Path, data: str | bytes, *, what: str = "--out", follow_symlinks: bool = True) -> Path:
    """Write ``data`` (text is UTF-8) to ``path`` by the rules of the module docstring; return the
    path written (a symlink's target for a link).

    Raises
    ------
    OutputError
        The path is refused (one line naming ``what`` and the path).
    OSError
        The write failed (a full disk): the temporary file is removed, the old file is whole.
    """
    with OutputSet() as out:
        written = out.stage(path, data, what=what, follow_symlinks=follow_symlinks)
        out.commit()
    return written


@dataclass
class OutputSet:
    """Outputs written as one unit: :meth:`stage` writes each under a temporary name (or opens a
    device), :meth:`remove` schedules a file's removal, :meth:`commit` puts everything in place;
    leaving the ``with`` block without a commit removes every temporary file, so a failed run keeps
    the previous outputs together (a report and its witnesses)."""

    _staged: list[tuple[_Target, str, str]] = field(default_factory=list)  # (target, temporary, what)
    _through: list[tuple[_Target, int, bytes, str]] = field(default_factory=list)
    _removals: list[Path] = field(default_factory=list)
    committed: bool = False

    def __enter__(self) -> OutputSet:
        return self

    def __exit__(self, *exc: object) -> None:
        if not self.committed:
            self.abort()

    def stage(self, path: str | Path, data: str | bytes, *, what: str = "--out", follow_symlinks: bool = True) -> Path:
        """Write ``data`` for ``path`` now under a temporary name (a device or FIFO is opened now and
        written at the commit); return the path it will have."""
        t = _target(path, what, follow_symlinks=follow_symlinks)
        if t.how == "through":
            fd = _OPEN_FIFOS.pop(str(t.path), None) if t.fifo else None
            self._through.append((t, fd if fd is not None else _open_through(t, what), _bytes(data), what))
        else:
            try:
                self._staged.append((t, _stage(t, _bytes(data)), what))
            except OSError:
                self.abort()
                raise
        return t.path

    def remove(self, path: str | Path) -> None:
        """Remove the regular file ``path`` at the commit (anything else there is left alone)."""
        self._removals.append(Path(path))

    def commit(self) -> None:
        """Rename every staged file into place and remove the scheduled files (interrupts held back),
        then write the devices and FIFOs.  Raises :class:`OutputError` when a target changed kind
        since it was checked (nothing further is renamed)."""
        try:
            with signals_held():
                for t, _, what in self._staged:
                    _still_replaceable(t, what)
                for t, tmp, _ in self._staged:
                    os.replace(tmp, t.path)
                    _unregister(tmp)
                for p in self._removals:
                    with contextlib.suppress(OSError):
                        if stat.S_ISREG(os.lstat(p).st_mode):
                            os.unlink(p)
                for d in {t.path.parent for t, _, _ in self._staged}:
                    _fsync_folder(d)
            for t, fd, data, what in self._through:
                try:
                    _write_all(fd, data)
                except OSError as exc:
                    raise OutputError(f"{what} {t.given}: write failed ({exc.strerror or exc})") from None
        except BaseException:
            self.abort()  # the temporary files not renamed yet are removed
            raise
        finally:
            self.committed = True
            self._staged.clear()
            self._close_through()

    def abort(self) -> None:
        """Remove every staged temporary file; nothing is put in place."""
        for _, tmp, _ in self._staged:
            _remove(tmp)
            _unregister(tmp)
        self._staged.clear()
        self._removals.clear()
        self._close_through()
        self.committed = True

    def _close_through(self) -> None:
        for _, fd, _, _ in self._through:
            with contextlib.suppress(OSError):
                os.close(fd)
        self._through.clear()


def _fsync_folder(d: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(d, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


# ---- folders -----------------------------------------------------------------------------------------------------
def new_folder(beside: Path, *, prefix: str) -> Path:
    """A fresh, registered temporary folder in ``beside`` (removed on every exit path unless it is
    put in place by :func:`replace_folder`); its mode follows the umask."""
    with signals_held():  # made and registered with no interrupt in between
        tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=beside))
        _register(str(tmp))
    os.chmod(tmp, file_mode(folder=True))
    return tmp


def remove_folder(path: Path) -> None:
    """Remove a temporary folder made by :func:`new_folder` and forget it."""
    _remove(str(path))
    _unregister(str(path))


@contextlib.contextmanager
def temporary_folder(*, prefix: str = "ltf-") -> Iterator[Path]:
    """A registered temporary folder in the system's temporary folder, removed when the block ends
    (SIGTERM included)."""
    tmp = new_folder(Path(tempfile.gettempdir()), prefix=prefix)
    try:
        yield tmp
    finally:
        remove_folder(tmp)


_RENAME_EXCHANGE = 2


def _exchange(a: Path, b: Path) -> bool:
    """Swap two paths atomically (Linux ``renameat2(RENAME_EXCHANGE)``); False where unsupported."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        fn = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd = -100
    rc = fn(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), _RENAME_EXCHANGE)
    if rc == 0:
        return True
    err = ctypes.get_errno()
    if err in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, getattr(errno, "EOPNOTSUPP", errno.ENOTSUP)):
        return False
    raise OSError(err, os.strerror(err), str(a))


def replace_folder(new: Path, out: Path) -> None:
    """Put the folder ``new`` (from :func:`new_folder`, beside ``out``) at ``out``: renamed when
    ``out`` is absent, else swapped with it atomically and the old folder removed.  ``out`` must be
    absent or a real folder the caller decided may be replaced (never a symlink: resolve it first)."""
    with signals_held():
        if not os.path.lexists(out):
            os.rename(new, out)
            _unregister(str(new))
            return
        if os.path.islink(out) or not out.is_dir():
            raise OutputError(f"{out}: not a folder; nothing replaced")
        if not _exchange(new, out):  # two renames; interrupts are held back between them
            old = Path(tempfile.mkdtemp(prefix=f".{out.name}.old-", dir=out.parent))
            _register(str(old))
            os.rmdir(old)
            os.rename(out, old)
            try:
                os.rename(new, out)
            except BaseException:
                os.rename(old, out)
                raise
            _unregister(str(new))
            new = old
    remove_folder(new)  # the old site, now at the temporary name (still registered: SIGTERM removes it)
