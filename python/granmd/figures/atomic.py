"""Files appear whole or not at all, as the C++ writers do (docs/file-formats.md): each is
written to "<name>.tmp.<pid>" in the same directory, flushed to disk, and renamed over <name>.
A failure (a full disk) removes the temporary and leaves the old file untouched."""
import os
from contextlib import contextmanager
from pathlib import Path


@contextmanager
def _replacing(path: Path):
    """Yields the temporary to write for path; renames it over path when the block succeeds,
    removes it when the block (or the rename) fails."""
    tmp = path.with_name(f"{path.name}.tmp.{os.getpid()}")
    try:
        yield tmp
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text(path, text, encoding="utf-8"):
    with _replacing(Path(path)) as tmp, open(tmp, "w", encoding=encoding) as f:
        f.write(text)


def savefig(fig, path, **kwargs):
    """fig.savefig(path) through a temporary; the format comes from path's suffix."""
    path = Path(path)
    with _replacing(path) as tmp:
        fig.savefig(tmp, format=path.suffix.lstrip("."), **kwargs)
