"""Files appear whole or not at all, as the C++ writers do (docs/file-formats.md): each is
written to "<name>.tmp.<pid>" in the same directory, flushed to disk, and renamed over <name>.
A failure (a full disk) removes the temporary and leaves the old file untouched."""
import os
from pathlib import Path


def _commit(tmp: Path, path: Path):
    with open(tmp, "rb") as f:
        os.fsync(f.fileno())
    os.replace(tmp, path)


def write_text(path, text, encoding="utf-8"):
    path = Path(path)
    tmp = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        with open(tmp, "w", encoding=encoding) as f:
            f.write(text)
        _commit(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def savefig(fig, path, **kwargs):
    """fig.savefig(path) through a temporary; the format comes from path's suffix."""
    path = Path(path)
    tmp = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        fig.savefig(tmp, format=path.suffix.lstrip("."), **kwargs)
        _commit(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
