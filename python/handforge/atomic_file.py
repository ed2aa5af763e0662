"""Files that appear complete or not at all (core/atomic_file.h): written to NAME.tmp, renamed."""
import os

from handforge.errors import FormatError


def write_lines_atomic(path, lines):
    """Writes each of `lines` (a list of str) plus '\\n' to path.tmp, then renames it to path."""
    path = os.fspath(path)
    tmp = path + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            for line in lines:
                f.write(line + "\n")
        os.replace(tmp, path)
    except OSError as e:
        _remove(tmp)
        raise FormatError(f"{path}: cannot write the file ({e.strerror})") from None
    except BaseException:
        _remove(tmp)
        raise


def _remove(path):
    try:
        os.remove(path)
    except OSError:
        pass
