"""YAML as the project's C++ loader (yaml-cpp, YAML 1.2 core schema) reads it, for the launchers'
Python helpers (hosts_file.py, pairs.py): 010 is ten (PyYAML's YAML 1.1 reads it as octal 8),
1e3 a number (YAML 1.1: a string), yes/no/on/off strings, no timestamps, no sexagesimals and no
merge keys; a duplicate key is an error (DuplicateKey), not the last value."""
import re

import yaml


class DuplicateKey(ValueError):
    """A key given twice in one map; the message names both lines."""


class Loader(yaml.SafeLoader):
    yaml_implicit_resolvers = {}


for _tag, _re, _first in (
        ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
        ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
        ("float", r"^(?:[-+]?(?:[.][0-9]+|[0-9]+(?:[.][0-9]*)?)(?:[eE][-+]?[0-9]+)?"
                  r"|[-+]?[.](?:inf|Inf|INF)|[.](?:nan|NaN|NAN))$", "-+0123456789."),
        ("null", r"^(?:~|null|Null|NULL|)$", ["~", "n", "N", ""])):
    Loader.add_implicit_resolver(f"tag:yaml.org,2002:{_tag}", re.compile(_re), list(_first))


def _int(loader, node):
    v = loader.construct_scalar(node)
    if v.startswith(("0o", "0x")):
        return int(v[2:], 8 if v[1] == "o" else 16)
    return int(v, 10)  # decimal, a leading zero too


def _map(loader, node):
    seen = {}  # ('<<' has no merge resolver here: a key like any other)
    for k, _ in node.value:
        key = loader.construct_object(k)
        if not isinstance(key, (str, int, float, bool, type(None))):
            continue  # construct_mapping refuses it
        if key in seen:
            raise DuplicateKey(f"line {k.start_mark.line + 1}: duplicate key '{key}' (first on line {seen[key]})")
        seen[key] = k.start_mark.line + 1
    return loader.construct_mapping(node)


Loader.add_constructor("tag:yaml.org,2002:int", _int)
Loader.add_constructor("tag:yaml.org,2002:map", _map)


def load(stream):
    """The document of `stream` (text or file); DuplicateKey or yaml.YAMLError when it is not valid."""
    return yaml.load(stream, Loader=Loader)
