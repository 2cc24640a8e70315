"""Atomic file output for the project's scripts.

Every output is written to a temporary file beside its target and renamed into place, so a
reader never sees half a file and a failed write leaves the old file as it was.
"""
import os
import tempfile


def write_with(path, write):
    """Calls write(temporary_path) to produce the file, then renames it to `path`."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=folder)
    os.close(fd)
    try:
        write(tmp)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def write_atomically(path, data):
    """Writes bytes (or text, as UTF-8) to `path` atomically."""
    if isinstance(data, str):
        data = data.encode("utf-8")

    def write(tmp):
        with open(tmp, "wb") as handle:
            handle.write(data)

    write_with(path, write)
