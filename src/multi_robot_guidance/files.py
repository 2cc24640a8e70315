"""Atomic file output for the project's scripts.

CSV tables are read with read_table. Every output is written to a temporary file beside its
target and renamed into place, so a reader never sees half a file and a failed write leaves the
old file as it was. The temporary is named `.<name>.tmp.<pid>.<random>`, as the C++ core names
its own (util/atomic_file.h), so that either side can clear what a killed writer left.
"""
import csv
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


def read_table(path, default_name, needed, program, what):
    """The rows (dicts) of the CSV `path`, or of `default_name` inside it when it is a folder.
    Exits naming `program` when it cannot be read or lacks a column of `needed` (then it is not
    a `what`)."""
    if os.path.isdir(path):
        path = os.path.join(path, default_name)
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise SystemExit("%s: cannot read %s (%s)" % (program, path, e.strerror))
    if not rows or not set(needed) <= set(rows[0]):
        raise SystemExit("%s: %s is not %s (needs columns %s)"
                         % (program, path, what, ", ".join(sorted(needed))))
    return rows
