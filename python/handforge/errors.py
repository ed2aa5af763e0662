"""The one error of the package: bad or missing input, named by file and line."""


class FormatError(ValueError):
    """A file is missing, malformed or inconsistent with the format (docs/formats.md).

    The message is one line that names the file (and the line, tar member or byte offset), the
    value found and what was expected, as handforge's own readers report it (core/error.h):
    ``out/frames.jsonl:17: joints.uvd: expected 21 [x, y, z] triples``.
    """
