"""The scripts' one reader of mambosim's JSON outputs (metrics.json, sweep.json, tune.json and the
flight-log commands' files): a file that is missing, cut short, not UTF-8 or not a JSON object is
one line naming it (JsonFileError), never a traceback."""
import json


class JsonFileError(Exception):
    """A JSON file that cannot be used, as "PATH: why"."""


def read_json_object(path):
    """The JSON object in the file `path`; JsonFileError saying why not."""
    path = str(path)
    try:
        with open(path, "rb") as f:
            raw = f.read()
    except OSError as e:
        raise JsonFileError(f"{path}: cannot read it: {e.strerror or e}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        raise JsonFileError(f"{path}: not UTF-8 text (byte 0x{raw[e.start]:02X} at byte {e.start + 1})") from None
    try:
        value = json.loads(text)
    except json.JSONDecodeError as e:
        cut = " (cut short?)" if not text.strip() or e.pos >= len(text.rstrip()) else ""
        raise JsonFileError(f"{path}: not valid JSON: {e.msg} at line {e.lineno} column {e.colno}{cut}") from None
    except RecursionError:
        raise JsonFileError(f"{path}: not valid JSON: nested too deeply") from None
    if not isinstance(value, dict):
        kind = {type(None): "null", list: "an array", str: "a string", bool: "a boolean"}.get(type(value), "a number")
        raise JsonFileError(f"{path}: expected a JSON object, got {kind}")
    return value


def require(obj, path, *keys):
    """obj[k0][k1]...: the value under the nested keys, JsonFileError naming the first one absent."""
    value = obj
    for i, k in enumerate(keys):
        if not isinstance(value, dict) or k not in value:
            raise JsonFileError(f"{path}: no {'.'.join(map(str, keys[:i + 1]))}")
        value = value[k]
    return value
