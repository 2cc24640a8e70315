"""Atomic file output for the project's scripts.

Every output is written to a temporary file beside its target and renamed into place, so a
reader never sees half a file and a failed write leaves the old file as it was. The temporary
is named `.<name>.tmp.<pid>.<random>`, as the C++ core names its own (util/atomic_file.h), so
that either side can clear what a killed writer left.
"""
import os
import tempfile


def write_with(path, write):
    """Calls write(temporary_path) to produce the file, then renames it to `path`."""
    folder = os.path.dirname(os.path.abspath(path))
    prefix = "." + os.path.basename(path) + ".tmp." + str(os.getpid()) + "."
    fd, tmp = tempfile.mkstemp(prefix=prefix, dir=folder)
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
