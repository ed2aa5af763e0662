"""Where the members of a POSIX ustar archive are, from its headers alone (the checks of
generator/dataset/tar_archive.cpp read_tar: magic, checksum, sizes, the end-of-archive block), so
that a frame can be read from a WebDataset shard without reading the shard."""
import os

from handforge.errors import FormatError

BLOCK = 512
_ZERO_BLOCK = bytes(BLOCK)


def index_tar(path):
    """{member name: (byte offset of its data, size)} of the regular files of the archive.

    Raises FormatError naming the file and byte offset on a truncated archive, a bad header or a
    member name that appears twice."""
    path = os.fspath(path)
    try:
        f = open(path, "rb")
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror})") from None
    with f:
        size = os.fstat(f.fileno()).st_size
        members = {}
        offset = 0
        while True:
            if offset + BLOCK > size:
                raise FormatError(f"{path}: truncated archive at byte {offset}, expected a header or two zero blocks")
            f.seek(offset)
            header = f.read(BLOCK)
            if header == _ZERO_BLOCK:
                return members
            name, data_size, regular = _parse_header(header, path, offset, size)
            if regular:
                if name in members:
                    raise FormatError(f"{path}: byte {offset}: member '{name}' appears twice")
                members[name] = (offset + BLOCK, data_size)
            offset += BLOCK + (data_size + BLOCK - 1) // BLOCK * BLOCK


def _parse_header(h, path, offset, file_size):
    if h[257:262] != b"ustar":
        raise FormatError(f"{path}: byte {offset}: not a ustar header")
    if _octal(h[148:156]) != _checksum(h):
        raise FormatError(f"{path}: byte {offset}: header checksum mismatch")
    data_size = _octal(h[124:136])
    if data_size is None or offset + BLOCK + data_size > file_size:
        raise FormatError(f"{path}: byte {offset}: member size beyond the end of the file")
    name = _text(h[0:100])
    prefix = _text(h[345:500])
    if prefix:
        name = prefix + "/" + name
    return name, data_size, h[156:157] in (b"0", b"\0")


def _octal(field):
    """The number of an octal field (digits up to a NUL or space); None when it holds another byte."""
    value = 0
    for byte in field:
        if byte in (0, 0x20):
            break
        if not 0x30 <= byte <= 0x37:
            return None
        value = value * 8 + byte - 0x30
    return value


def _checksum(h):
    # The checksum field itself counts as eight spaces (ustar).
    return sum(h[:148]) + 8 * 0x20 + sum(h[156:])


def _text(field):
    return field.split(b"\0", 1)[0].decode("utf-8", errors="replace")
