"""Write-then-rename, so that a failed command leaves no half-written output.

The temporary file is ``.<name>.<pid>.<random>.tmp`` beside the target: it is removed on any
exception (Ctrl-C, and SIGTERM, which the command line turns into an exit), and one left by
a process killed outright (SIGKILL, a node failure) is removed by the next write of the same
target once no live process of that pid holds it.

Only a regular file or a new path is replaced: :func:`target_kind` refuses any other existing
target (a device node, a FIFO, a socket, a directory, or a link to one), and ``/dev/null``
(or a link to it) discards the output: it is written to a private temporary folder, then
removed. Folders the write created are removed again when it fails.

A command's outputs are all or nothing (:func:`all_or_nothing`, around every command): when
it fails after some of them were written, those it made are removed and those it replaced
are restored (the replaced file is kept as a hard link until the command ends).
"""

from __future__ import annotations

import contextlib
import errno
import os
import re
import shutil
import stat
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

from granular_cg.errors import InputError

#: st_mode test -> what the target is, for the message that refuses it
_NOT_REGULAR = ((stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                (stat.S_ISFIFO, "a FIFO (named pipe)"), (stat.S_ISSOCK, "a socket"))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale(target: Path) -> list[Path]:
    """Remove temporaries (and kept old versions) of ``target`` left by processes that no
    longer run."""
    pattern = re.compile(rf"^\.{re.escape(target.name)}\.(\d+)\.[^.]+\.(tmp|old)$")
    removed = []
    try:
        names = os.listdir(target.parent)
    except OSError:
        return removed
    for name in names:
        m = pattern.match(name)
        if m and int(m.group(1)) != os.getpid() and not _alive(int(m.group(1))):
            with contextlib.suppress(OSError):
                (target.parent / name).unlink()
                removed.append(target.parent / name)
    return removed


def _is_null(st: os.stat_result) -> bool:
    """Whether ``st`` is the null device's."""
    try:
        null = os.stat(os.devnull)
    except OSError:
        return False
    return stat.S_ISCHR(st.st_mode) and st.st_rdev == null.st_rdev


def target_kind(target: str | os.PathLike) -> str:
    """What an output path is: ``"new"`` (nothing there, or a dangling link), ``"file"`` (a
    regular file, or a link to one: replaced) or ``"discard"`` (the null device, or a link to
    it). InputError naming the path for any other target, an empty name or a name the
    system refuses."""
    path = os.fspath(target)
    if not path:
        raise InputError("an empty output path: expected a file name (-o /dev/null discards "
                         "the output)", path="''")
    try:
        st = os.stat(path)
    except FileNotFoundError:
        return "new"
    except NotADirectoryError:
        return "new"  # a folder of the path is a file: the output's folder check names it
    except OSError as exc:
        if exc.errno == errno.ENAMETOOLONG:
            raise InputError("the name is too long for the file system", path=path) from None
        raise InputError(f"cannot be written ({exc.strerror})", path=path) from None
    if stat.S_ISREG(st.st_mode):
        return "file"
    if _is_null(st):
        return "discard"
    if stat.S_ISDIR(st.st_mode):
        raise InputError("is a directory; expected a file name", path=path)
    what = next((name for test, name in _NOT_REGULAR if test(st.st_mode)), "not a file")
    link = f" (a link to {os.path.realpath(path)})" if os.path.islink(path) else ""
    raise InputError(f"is {what}{link}, not a regular file: granflow replaces only regular "
                     "files, atomically (-o /dev/null discards the output)", path=path)


def discards(target: str | os.PathLike) -> bool:
    """Whether writing ``target`` discards the output (``/dev/null`` or a link to it)."""
    try:
        return bool(os.fspath(target)) and _is_null(os.stat(target))
    except (OSError, ValueError):
        return False


@contextlib.contextmanager
def discarded(name: str) -> Iterator[Path]:
    """A path ``name`` in a new private temporary folder, removed afterwards whatever
    happens: where an output to ``/dev/null`` is written."""
    folder = Path(tempfile.mkdtemp(prefix=f"granflow-discard.{os.getpid()}."))
    try:
        yield folder / name
    finally:
        shutil.rmtree(folder, ignore_errors=True)


@contextlib.contextmanager
def discarding(target: str | os.PathLike, name: str) -> Iterator[str]:
    """``target`` itself, or for the null device a path ``name`` in a private temporary
    folder, removed afterwards: for writers that name their files after the output's."""
    if not discards(target):
        yield os.fspath(target)
        return
    with discarded(name) as tmp:
        yield os.fspath(tmp)


def make_folders(folder: Path) -> list[Path]:
    """Create ``folder`` and its missing parents; the folders created, deepest first."""
    missing = []
    probe = folder
    while not probe.exists() and probe != probe.parent:
        missing.append(probe)
        probe = probe.parent
    folder.mkdir(parents=True, exist_ok=True)
    return missing


def remove_folders(created: list[Path]) -> None:
    """Remove the folders :func:`make_folders` created, deepest first, while empty."""
    for folder in created:
        try:
            folder.rmdir()
        except OSError:
            return


@contextlib.contextmanager
def atomic_path(target: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``target``; rename it onto ``target`` on success.

    On any exception the temporary file and the folders made for it are removed and
    ``target`` is left untouched. ``target`` must be new or a regular file
    (:func:`target_kind`); for ``/dev/null`` the temporary is in a private folder and
    removed, so the output is discarded.
    """
    kind = target_kind(target)  # before Path(): Path("") is "."
    target = Path(target)
    if kind == "discard":
        with discarded(target.name) as tmp:
            yield tmp
        return
    created = make_folders(target.parent)
    try:
        remove_stale(target)
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp",
                                   dir=target.parent)
    except BaseException:
        remove_folders(created)
        raise
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp_path, 0o666 & ~umask)  # mkstemp makes 0600; outputs get the usual mode
        _replace(tmp_path, target, created)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp_path.unlink()
        remove_folders(created)
        raise


#: the outputs written in the open :func:`all_or_nothing` block: (target, the kept old
#: version or None when the target was new, the folders made for it); None: no block open
_WRITTEN: list[tuple[Path, Path | None, list[Path]]] | None = None


def _replace(tmp: Path, target: Path, created: list[Path]) -> None:
    """Rename ``tmp`` onto ``target``; inside :func:`all_or_nothing` keep what it replaces."""
    if _WRITTEN is None:
        os.replace(tmp, target)
        return
    old = None
    if target.is_file() and not target.is_symlink():
        old = target.parent / f".{target.name}.{os.getpid()}.{os.urandom(4).hex()}.old"
        try:
            os.link(target, old)
        except OSError:  # a file system without hard links: the old version cannot be kept
            old = None
    try:
        os.replace(tmp, target)
    except BaseException:
        if old is not None:
            old.unlink(missing_ok=True)
        raise
    _WRITTEN.append((target, old, created))


def _undo(written: list[tuple[Path, Path | None, list[Path]]]) -> None:
    """Restore what the outputs replaced, remove those that were new, last first."""
    for target, old, created in reversed(written):
        with contextlib.suppress(OSError):
            if old is not None:
                os.replace(old, target)
            else:
                target.unlink()
                remove_folders(created)


@contextlib.contextmanager
def all_or_nothing(succeeded: Callable[[BaseException], bool] = lambda exc: False
                   ) -> Iterator[None]:
    """The outputs written in the block stay only if it ends without an exception (or with
    one ``succeeded`` calls success, e.g. an exit with status 0): otherwise those it made are
    removed and those it replaced restored. Nested blocks belong to the outermost."""
    global _WRITTEN
    if _WRITTEN is not None:
        yield
        return
    _WRITTEN = []
    try:
        yield
    except BaseException as exc:
        written, _WRITTEN = _WRITTEN, None
        if not succeeded(exc):
            _undo(written)
            raise
        _forget(written)
        raise
    written, _WRITTEN = _WRITTEN, None
    _forget(written)


def _forget(written: list[tuple[Path, Path | None, list[Path]]]) -> None:
    """Remove the kept old versions: the outputs are final."""
    for _, old, _ in written:
        if old is not None:
            old.unlink(missing_ok=True)


@contextlib.contextmanager
def final_writes() -> Iterator[None]:
    """Writes in the block are final at once, outside any :func:`all_or_nothing` (a run's
    manifest must say that the run failed)."""
    global _WRITTEN
    saved, _WRITTEN = _WRITTEN, None
    try:
        yield
    finally:
        _WRITTEN = saved
