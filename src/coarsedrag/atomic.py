"""Every output is written under a temporary name beside its target and renamed into place
when complete, so an interrupted stage never leaves a file that looks whole, and a failed
rewrite leaves the previous result untouched. OS failures (disk full, read-only or missing
directory, a file where a directory should be) become one clear :class:`OutputError` that
names the target."""

from __future__ import annotations

import errno
import os
import shutil
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

REASONS = {
    errno.ENOSPC: "no space left on the device",
    errno.EDQUOT: "disk quota exceeded",
    errno.EROFS: "the file system is read-only",
    errno.EACCES: "permission denied",
    errno.EPERM: "operation not permitted",
    errno.ENOTDIR: "a path component is a file, not a directory",
    errno.EEXIST: "a path component is a file, not a directory",
    errno.ENOENT: "the directory does not exist",
}


class OutputError(OSError):
    """An output that could not be written; the message names it and why."""

    def __str__(self) -> str:
        return str(self.strerror)


@contextmanager
def output(target: str | Path) -> Iterator[Path]:
    """``with output(path) as tmp:`` write ``tmp``; on success it replaces ``path``."""
    target = Path(target)
    tmp = target.with_name(f".{target.name}.part-{os.getpid()}")
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        yield tmp
        os.replace(tmp, target)
    except BaseException as exc:
        _discard(tmp)
        if isinstance(exc, OutputError):
            raise
        cause = _os_error(exc)
        if cause is None:
            raise
        reason = REASONS.get(cause.errno or 0, cause.strerror or str(cause))
        raise OutputError(
            cause.errno or 0,
            f"cannot write {target}: {reason}; nothing was overwritten "
            "(free space or fix the directory, then run again)",
        ) from exc


def _os_error(exc: BaseException) -> OSError | None:
    """The OSError behind ``exc``: itself, or one in its chain (writers such as matplotlib's
    PDF backend turn a full disk into an unrelated error raised while handling it)."""
    seen: set[int] = set()
    e: BaseException | None = exc
    while e is not None and id(e) not in seen:
        if isinstance(e, OSError):
            return e
        seen.add(id(e))
        e = e.__cause__ or e.__context__
    return None


def write_json(target: str | Path, data: object) -> Path:
    """``data`` as indented JSON, atomically."""
    import json

    with output(target) as tmp:
        tmp.write_text(json.dumps(data, indent=2))
    return Path(target)


def ensure_space(target: str | Path, nbytes: int) -> None:
    """Refuse up front (OutputError, ENOSPC) when the target's file system has less than
    ``nbytes`` free: some writers (HDF5) cannot fail cleanly once the disk fills mid-write."""
    target = Path(target)
    where = target.parent
    while not where.exists() and where != where.parent:
        where = where.parent
    free = shutil.disk_usage(where).free
    if free < nbytes:
        raise OutputError(
            errno.ENOSPC,
            f"cannot write {target}: no space left on the device ({free / 1e6:.3g} MB free, "
            f"about {nbytes / 1e6:.3g} MB needed); nothing was overwritten "
            "(free space, then run again)",
        )


def _discard(tmp: Path) -> None:
    try:
        tmp.unlink()
    except OSError:
        pass
