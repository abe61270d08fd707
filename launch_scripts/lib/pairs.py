#!/usr/bin/python3
"""The `pairs` list of an experiment YAML: several independent master/slave pairs in one run.
Used by launch_scripts/run.sh and run_hosts.sh before anything starts.

  pairs.py plan CONFIG --out OUT --check-bin BIN [--set k=v ...] [--duration S]
      CONFIG without `pairs`: prints `PAIR_NAMES=()` and writes nothing (the launcher runs as before).
      With `pairs`: writes OUT/pairs/<name>/config.yaml per pair (the base config without `pairs`,
      the pair's overrides merged in, relative paths made absolute) and OUT/pairs.json, refuses
      duplicate names and topic prefixes, checks every pair's config with `BIN --check-config`
      (the nodes' own loader, with the run's --set and --duration), and prints bash assignments
      PAIR_NAMES=(...) PAIR_CONFIGS=(...) PAIR_PREFIXES=(...) (each pair's dds.topic_prefix after the
      --set overrides). Exit 1 naming the pair and the key of every problem.
  pairs.py prefix CONFIG [--set k=v ...]
      CONFIG's dds.topic_prefix after the --set overrides (a config without pairs; the secure
      profile's permissions name it).
  pairs.py render CONFIG --pair NAME --config-dir DIR
      one pair's config on stdout with its relative paths made absolute against DIR (another
      host's checkout of CONFIG's folder; run_hosts.sh).

Schema (example: config/pairs/three_pairs.yaml; README "Many pairs"):
  pairs:                         # top level, beside run, arm, ...
    - name: a                    # required: the pair's folder OUT/pairs/a ([A-Za-z0-9][A-Za-z0-9._-]*)
      dds: {topic_prefix: pa}    # any config key, nested as in the config: maps merge, other values
      run: {seed: 2}             # (numbers, lists, strings) replace the base config's
      channel: {forward: {process: smooth, max_s: 0.3}}
A pair's topic prefix (dds.topic_prefix after the pair's overrides and the run's --set) must be
its own: the pairs share the DDS domain unless a pair sets dds.domain.
"""

import copy
import json
import os
import re
import shlex
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import teleop_cli  # noqa: E402
import yaml  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import yaml12  # noqa: E402

NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
# Keys holding a path the loader resolves against the YAML file's folder (config/README.md).
PATH_KEYS = (("human", "csv_path"), ("channel", "forward", "trace_path"), ("channel", "backward", "trace_path"),
             ("security", "dir"))
DEFAULT_PREFIX = "teleop"


class PairsError(Exception):
    """A problem with the pairs list; the message names the file, the pair and the key."""




def load_yaml(path):
    try:
        with open(path) as f:
            return yaml12.load(f)  # as the C++ loader reads it (YAML 1.2: 010 is ten)
    except OSError as e:
        raise PairsError(f"{path}: cannot read: {e.strerror}")
    except yaml12.DuplicateKey as e:
        raise PairsError(f"{path}: {e}")
    except yaml.YAMLError as e:
        raise PairsError(f"{path}: not valid YAML: {e}")


def merge(base, over):
    """`over` merged into `base`: maps merge key by key, anything else replaces."""
    if not isinstance(base, dict) or not isinstance(over, dict):
        return over
    out = dict(base)
    for k, v in over.items():
        out[k] = merge(base[k], v) if k in base else v
    return out


def absolute_paths(doc, config_dir):
    """The relative paths of PATH_KEYS made absolute against config_dir (where the loader would have
    resolved them), so the pair's config works from its own folder."""
    for keys in PATH_KEYS:
        node = doc
        for k in keys[:-1]:
            node = node.get(k) if isinstance(node, dict) else None
        v = node.get(keys[-1]) if isinstance(node, dict) else None
        if isinstance(v, str) and v and not os.path.isabs(v):
            node[keys[-1]] = os.path.normpath(os.path.join(config_dir, v))
    return doc


def after_sets(doc, sets):
    """doc after the --set overrides, in order, as the nodes' loader applies them
    (common/src/config/config_overrides.cpp; launch_scripts/lib/hosts_file.py apply_sets): key.path=value
    with a YAML value, a missing or empty section on the way made a map, and a map value merged key by
    key into a map already there (`--set 'dds={topic_prefix: x}'` is `--set dds.topic_prefix=x`; the
    section's other keys stay); anything else replaces."""
    out = copy.deepcopy(doc) if isinstance(doc, dict) else {}
    for s in sets:
        key, eq, val = s.partition("=")
        parts = key.strip(" \t").split(".")
        if not eq or not all(re.fullmatch(r"[A-Za-z0-9_]+", p) for p in parts):
            raise PairsError(f"--set '{s}': must look like key.path=value, the key dot-separated names like master.K1")
        try:
            value = yaml12.load(val)
        except (yaml12.DuplicateKey, yaml.YAMLError) as e:
            raise PairsError(f"--set {s}: not valid YAML: {e}")
        node = out
        for i, k in enumerate(parts[:-1]):
            if node.get(k) is None:
                node[k] = {}
            elif not isinstance(node[k], dict):
                raise PairsError(f"--set {s}: {'.'.join(parts[:i + 1])} is not a section, cannot set {key}")
            node = node[k]
        node[parts[-1]] = merge(node[parts[-1]], value) if parts[-1] in node else value
    return out


def value_after_sets(doc, sets, key_path, default):
    """key_path's value in doc after the --set overrides (after_sets: in order, maps merged key by key)."""
    node = after_sets(doc, sets)
    for k in key_path.split("."):
        node = node.get(k) if isinstance(node, dict) else None
    return default if node is None else node


def expand(config):
    """[(name, pair config dict with relative paths as written)] or [] when config has no pairs."""
    doc = load_yaml(config)
    if not isinstance(doc, dict) or "pairs" not in doc:
        return []
    pairs = doc.pop("pairs")
    if not isinstance(pairs, list) or not pairs:
        raise PairsError(f"{config}: pairs: must be a non-empty list of pairs, each a map with a 'name'")
    out, seen = [], {}
    for i, p in enumerate(pairs):
        where = f"{config}: pairs[{i}]"
        if not isinstance(p, dict):
            raise PairsError(f"{where}: must be a map with 'name' and the pair's config keys (got {p!r})")
        name = p.get("name")
        if not isinstance(name, str) or not NAME_RE.match(name):
            raise PairsError(f"{where}.name: required, a folder name matching {NAME_RE.pattern} (got {name!r})")
        if name in seen:
            raise PairsError(f"{where}.name: '{name}' is also pairs[{seen[name]}]'s: every pair needs its own name")
        seen[name] = i
        over = {k: v for k, v in p.items() if k != "name"}
        out.append((name, merge(copy.deepcopy(doc), over)))  # each pair its own copy of the base
    return out


def check_prefixes(config, pairs, sets):
    seen = {}
    for i, (name, doc) in enumerate(pairs):
        prefix = value_after_sets(doc, sets, "dds.topic_prefix", DEFAULT_PREFIX)
        if prefix in seen:
            j, other = seen[prefix]
            via = (" (a --set gives every pair the same)"
                   if value_after_sets(doc, [], "dds.topic_prefix", DEFAULT_PREFIX) != prefix else "")
            raise PairsError(f"{config}: pairs[{i}] ({name}): dds.topic_prefix '{prefix}' is also pair '{other}''s "
                             f"(pairs[{j}]){via}: every pair needs its own topic prefix")
        seen[prefix] = (i, name)


def dump(doc):
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=False, width=1000)


def check_config(bin_path, path, sets, duration):
    """'' when `BIN --check-config` accepts the config, else its message (without the program's prefix)."""
    cmd = [bin_path, "--config", path, "--check-config"]
    for s in sets:
        cmd += ["--set", s]
    if duration:
        cmd += ["--duration", duration]
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired) as e:
        return f"{bin_path} --check-config could not run: {e}"
    if r.returncode == 0:
        return ""
    msg = (r.stderr.strip() or r.stdout.strip() or f"status {r.returncode}").splitlines()
    return re.sub(r"^\S+: config error: ", "", " / ".join(msg))


def plan(args):
    config = os.path.realpath(args.config)
    pairs = expand(config)
    if not pairs:
        return "PAIR_NAMES=()\nPAIR_CONFIGS=()\nPAIR_PREFIXES=()\n"
    check_prefixes(args.config, pairs, args.sets)
    problems, rows, paths = [], [], []
    for i, (name, doc) in enumerate(pairs):
        folder = os.path.join(args.out, "pairs", name)
        os.makedirs(folder, exist_ok=True)
        path = os.path.join(folder, "config.yaml")
        with open(path, "w") as f:
            f.write(f"# pair '{name}' (pairs[{i}]) of {config}, expanded by launch_scripts/lib/pairs.py\n")
            f.write(dump(absolute_paths(doc, os.path.dirname(config))))
        msg = check_config(args.check_bin, path, args.sets, args.duration)
        if msg:
            problems.append(f"pair '{name}' (pairs[{i}] of {args.config}): {msg}")
        rows.append({"name": name, "config": path,
                     "topic_prefix": value_after_sets(doc, args.sets, "dds.topic_prefix", DEFAULT_PREFIX),
                     "seed": value_after_sets(doc, args.sets, "run.seed", None),
                     "domain": value_after_sets(doc, args.sets, "dds.domain", 0)})
        paths.append(path)
    if problems:
        raise PairsError("\n".join(problems) + f"\n{len(problems)} of {len(pairs)} pair(s) refused: nothing started")
    with open(os.path.join(args.out, "pairs.json"), "w") as f:
        json.dump({"config": config, "pairs": rows}, f, indent=2)
        f.write("\n")
    q = shlex.quote
    return (f"PAIR_NAMES=({' '.join(q(n) for n, _ in pairs)})\n"
            f"PAIR_CONFIGS=({' '.join(q(p) for p in paths)})\n"
            f"PAIR_PREFIXES=({' '.join(q(str(r['topic_prefix'])) for r in rows)})\n")


def render(args):
    for name, doc in expand(os.path.realpath(args.config)):
        if name == args.pair:
            return dump(absolute_paths(doc, args.config_dir))
    raise PairsError(f"{args.config}: no pair named '{args.pair}'")


def main():
    ap = teleop_cli.ArgumentParser(prog="pairs.py", description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["plan", "render", "prefix"])
    ap.add_argument("config")
    ap.add_argument("--out", help="plan: the run folder")
    ap.add_argument("--check-bin", help="plan: a node binary with --check-config (build/master_node/master_node)")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--duration")
    ap.add_argument("--pair", help="render: the pair's name")
    ap.add_argument("--config-dir", help="render: the folder relative paths resolve against")
    args = ap.parse_args()
    prog = os.environ.get("TELEOP_PROG", "pairs.py")
    try:
        if args.mode == "prefix":
            doc = load_yaml(os.path.realpath(args.config))
            print(value_after_sets(doc if isinstance(doc, dict) else {}, args.sets, "dds.topic_prefix", DEFAULT_PREFIX))
        elif args.mode == "plan":
            if not args.out or not args.check_bin:
                ap.error("plan needs --out and --check-bin")
            sys.stdout.write(plan(args))
        else:
            if not args.pair or not args.config_dir:
                ap.error("render needs --pair and --config-dir")
            sys.stdout.write(render(args))
    except PairsError as e:
        for line in str(e).splitlines():
            print(f"{prog}: {line}", file=sys.stderr)
        return teleop_cli.EXIT_USAGE
    return teleop_cli.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
