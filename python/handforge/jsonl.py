"""JSON Lines files as handforge writes them: one object per line, blank lines skipped."""
import json

from handforge.errors import FormatError


def parse_json(text, where):
    try:
        return json.loads(text)
    except (ValueError, UnicodeDecodeError) as e:  # JSONDecodeError is a ValueError
        raise FormatError(f"{where}: invalid JSON ({e})") from None


def read_jsonl(path, parse):
    """[parse(obj, "path:line") for every non-blank line], in file order."""
    path = str(path)
    try:
        f = open(path, "rb")
    except OSError as e:
        raise FormatError(f"{path}: cannot read the file ({e.strerror})") from None
    with f:
        out = []
        for number, line in enumerate(f, start=1):
            if line.strip():
                where = f"{path}:{number}"
                out.append(parse(parse_json(line, where), where))
        return out
