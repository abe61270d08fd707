#!/usr/bin/python3
"""The hosts file of launch_scripts/run_hosts.sh: reads and checks it, checks every host, measures
the clocks.

  hosts_file.py plan HOSTS.yaml --repo R --config C [--set k=v ...] [--duration S] [--build-dir B]
                [--pairs-json OUT/pairs.json]
      checks the hosts file and prints bash assignments for run_hosts.sh (per role: host, reach
      command, address, interface, repo, build dir, runs dir, peers; the run's domain and duration).
      With --pairs-json (a config with a pairs list, launch_scripts/lib/pairs.py): the same per pair
      index i and role, suffixed _i (HOST_master_0, ...), each pair placed by `roles` and its own
      entry under `pairs`.
  hosts_file.py check HOSTS.yaml --repo R --config C [...] --out HOSTS.json [--max-clock-offset-ms X]
                [--arm external]
      one session per host through its reach command: the clock offset (round trips), the git
      commit and uncommitted changes, the config's hash, the binaries (with --arm external also
      fake_arm_driver on the nodes' hosts), the run's UDP ports; writes HOSTS.json (merged into the
      summary) and exits 1 naming every problem.

Schema (config/hosts/example.yaml; README "Multi-host experiments"):
  hosts:                       # one entry per machine, keyed by a name
    NAME:
      address: 10.0.0.1        # required: how the other hosts reach it (IPv4 or hostname), its own:
                               # two hosts with one address are refused (except loopback 127.x.x.x,
                               # several "hosts" on this machine, as the e2e tests run them)
      iface: eth0              # this host's interface or address for DDS (default: address)
      reach: ssh lab@10.0.0.1  # command prefix that runs a command there (default: ssh NAME);
                               # a string (split as the shell would) or a list
      repo: /home/lab/teleop   # the repository there (default: the launcher's own path)
      build_dir: build         # relative to repo, or absolute (default: run_hosts.sh --build-dir, else build)
      runs_dir: runs/remote    # where the processes write, relative to repo or absolute
  roles: {master: NAME, slave: NAME, shaper: NAME}   # required, each a host above
  pairs:                       # optional, a config with a pairs list: where a pair's processes run
    PAIR: {slave: NAME}        # (any of the three roles; the others as under roles)
  max_clock_offset_ms: 1.0     # refuse to start when a host's clock may differ more (default 1.0;
                               # a finite number > 0)
The hosts file is YAML 1.2 (010 is ten, 1e3 a number, yes/no strings; a duplicate key is refused).
The run's domain and duration are read as the nodes will read them: the config (with a pairs list,
each pair's config from --pairs-json) after the --set overrides, applied as the loader applies them
(common/src/config/config_overrides.cpp; a map value merged key by key into an existing section),
the scalars as its reader does (an unquoted decimal integer; a finite number); what the nodes would
refuse is refused here, naming the key. Numeric options are range-checked (usage error, exit 1).
"""

import hashlib
import json
import math
import os
import re
import select
import shlex
import socket
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "tools"))
import teleop_cli  # noqa: E402
import yaml  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import yaml12  # noqa: E402

ROLES = ("shaper", "slave", "master")
BINARIES = {"master": "master_node/master_node", "slave": "slave_node/slave_node",
            "shaper": "channel_shaper/channel_shaper", "arm": "fake_arm_driver/fake_arm_driver"}
HOST_KEYS = {"address", "iface", "reach", "repo", "build_dir", "runs_dir"}
TOP_KEYS = {"hosts", "roles", "pairs", "max_clock_offset_ms"}
DEFAULT_MAX_OFFSET_MS = 1.0
MAX_DURATION_S = 1e6  # config_limits.hpp kMaxDurationS
MAX_ROUNDS = 1000
MAX_TIMEOUT_S = 3600.0
NAME_RE = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")
IPV4_RE = re.compile(r"^([0-9]{1,3}\.){3}[0-9]{1,3}$")
HOST_LABEL_RE = re.compile(r"^[A-Za-z0-9]([A-Za-z0-9-]{0,61}[A-Za-z0-9])?$")
IFACE_RE = re.compile(r"^[A-Za-z0-9_.:@-]{1,15}$")


def valid_ipv4(text):
    """Four decimal octets 0..255 without leading zeros (999.1.1.1, 1.2.3 and 01.2.3.4 are not)."""
    return bool(IPV4_RE.match(text)) and all(o == "0" or (o[0] != "0" and int(o) <= 255) for o in text.split("."))


def valid_host_name(text):
    """A DNS host name: labels of letters, digits and inner hyphens, 253 characters at most, and not
    all digits and dots (that must be an IPv4 address)."""
    return (len(text) <= 253 and not re.fullmatch(r"[0-9.]+", text)
            and all(HOST_LABEL_RE.match(label) for label in text.split(".")))


class HostsError(Exception):
    """A problem with the hosts file, the config or a host; the message names where."""


# Numbers as the C++ programs read them (common/include/teleop/util/cli.hpp, config_reader.cpp):
# decimal only (010 is ten, no 0x, no 1_000), and a number must be finite.
DECIMAL_INT_RE = re.compile(r"[-+]?[0-9]+")
DECIMAL_FLOAT_RE = re.compile(r"[-+]?([0-9]+[.]?[0-9]*|[.][0-9]+)([eE][-+]?[0-9]+)?")
NON_FINITE_RE = re.compile(r"[-+]?[.]?(inf|infinity|nan)", re.IGNORECASE)


def parse_decimal(text):
    """The finite number a decimal text spells, else None (inf, nan, 0x10, 1_0, '' all None)."""
    if not isinstance(text, str) or not DECIMAL_FLOAT_RE.fullmatch(text):
        return None
    v = float(text)
    return v if math.isfinite(v) else None




def _positive_ms(where, v):
    """A hosts-file or command-line bound in ms: a finite number > 0."""
    try:
        f = float(v) if not isinstance(v, bool) and isinstance(v, (int, float)) else None
    except OverflowError:  # an integer beyond a double
        f = None
    if f is None or not math.isfinite(f) or not f > 0:
        raise HostsError(f"{where}: must be a finite positive number of ms (got {v!r})")
    return f


def _unknown(path, where, got, allowed):
    extra = sorted(set(got) - allowed)
    if extra:
        raise HostsError(f"{path}: {where}: unknown key '{extra[0]}' (allowed: {', '.join(sorted(allowed))})")


def _string(path, key_path, v):
    if not isinstance(v, str) or not v:
        raise HostsError(f"{path}: {key_path}: must be a non-empty string (got {v!r})")
    return v


def _under(repo, p):
    return p if os.path.isabs(p) else os.path.join(repo, p)


def load_hosts(path, repo_default, build_default="build", pair_names=None):
    """The checked hosts file: {'hosts': {name: {...}}, 'roles': {role: name}, 'max_clock_offset_ms'}
    and, with pair_names (the config's pairs), 'pairs': [{role: name} per pair]."""
    try:
        with open(path) as f:
            doc = yaml12.load(f)
    except OSError as e:
        raise HostsError(f"{path}: cannot read: {e.strerror}")
    except yaml12.DuplicateKey as e:
        raise HostsError(f"{path}: {e}")
    except yaml.YAMLError as e:
        raise HostsError(f"{path}: not valid YAML: {e}")
    if not isinstance(doc, dict):
        raise HostsError(f"{path}: must be a map with 'hosts' and 'roles'")
    _unknown(path, "top level", doc, TOP_KEYS)
    for k in ("hosts", "roles"):
        if not isinstance(doc.get(k), dict) or not doc[k]:
            raise HostsError(f"{path}: {k}: required, a non-empty map")
    hosts, addresses = {}, {}  # addresses: address -> the first host with it
    for name, h in doc["hosts"].items():
        kp = f"hosts.{name}"
        if not isinstance(name, str) or not NAME_RE.match(name):
            raise HostsError(f"{path}: {kp}: a host name must match {NAME_RE.pattern}")
        if not isinstance(h, dict):
            raise HostsError(f"{path}: {kp}: must be a map with at least 'address'")
        _unknown(path, kp, h, HOST_KEYS)
        if "address" not in h:
            raise HostsError(f"{path}: {kp}.address: required (the address the other hosts reach it at)")
        addr = _string(path, kp + ".address", h["address"])
        if not valid_ipv4(addr) and not valid_host_name(addr):
            raise HostsError(f"{path}: {kp}.address: '{addr}' is not a valid IPv4 address (four numbers 0..255) "
                             "or host name")
        iface = h.get("iface", addr if valid_ipv4(addr) else None)
        if iface is None:
            raise HostsError(f"{path}: {kp}.iface: required when the address '{addr}' is not an IPv4 address")
        if not IFACE_RE.match(_string(path, kp + ".iface", iface)):
            raise HostsError(f"{path}: {kp}.iface: '{iface}' is neither an IPv4 address nor an interface name")
        if re.fullmatch(r"[0-9.]+", iface) and not valid_ipv4(iface):
            raise HostsError(f"{path}: {kp}.iface: '{iface}' is not a valid IPv4 address (four numbers 0..255)")
        if addr in addresses and not addr.startswith("127."):
            raise HostsError(f"{path}: {kp}.address: '{addr}' is also host '{addresses[addr]}''s: each host needs its "
                             "own address (loopback 127.x.x.x excepted: several \"hosts\" on this machine)")
        addresses.setdefault(addr, name)
        reach = h.get("reach", ["ssh", "-o", "BatchMode=yes", name])
        if isinstance(reach, str):
            try:
                reach = shlex.split(reach)
            except ValueError as e:
                raise HostsError(f"{path}: {kp}.reach: {e}")
        if not isinstance(reach, list) or not reach or not all(isinstance(a, str) and a for a in reach):
            raise HostsError(f"{path}: {kp}.reach: must be a command (string or list of strings), got {reach!r}")
        repo = _string(path, kp + ".repo", h.get("repo", repo_default))
        if not os.path.isabs(repo):
            raise HostsError(f"{path}: {kp}.repo: must be an absolute path (got '{repo}')")
        build = _under(repo, _string(path, kp + ".build_dir", h.get("build_dir", build_default)))
        runs = _under(repo, _string(path, kp + ".runs_dir", h.get("runs_dir", "runs/remote")))
        hosts[name] = {"address": addr, "iface": iface, "reach": reach, "repo": repo, "build_dir": build,
                       "runs_dir": runs}
    roles = doc["roles"]
    _unknown(path, "roles", roles, set(ROLES))
    for r in ROLES:
        if r not in roles:
            raise HostsError(f"{path}: roles.{r}: required (the host that runs the {r})")
        if roles[r] not in hosts:
            raise HostsError(f"{path}: roles.{r}: '{roles[r]}' is not a host under 'hosts' "
                             f"({', '.join(sorted(hosts))})")
    bound = _positive_ms(f"{path}: max_clock_offset_ms", doc.get("max_clock_offset_ms", DEFAULT_MAX_OFFSET_MS))
    used = {roles[r] for r in ROLES}
    if len(used) == 1:
        raise HostsError(f"{path}: roles: all three on host '{roles['master']}': use launch_scripts/run.sh there")
    placed = doc.get("pairs") or {}
    if not isinstance(placed, dict):
        raise HostsError(f"{path}: pairs: must be a map of pair name to {{master|slave|shaper: HOST}}")
    if placed and pair_names is None:
        raise HostsError(f"{path}: pairs: the config has no pairs list to place")
    pair_roles = []
    for name in pair_names or []:
        over = placed.get(name) or {}
        if not isinstance(over, dict):
            raise HostsError(f"{path}: pairs.{name}: must be a map of role to host")
        _unknown(path, f"pairs.{name}", over, set(ROLES))
        for r, h in over.items():
            if h not in hosts:
                raise HostsError(f"{path}: pairs.{name}.{r}: '{h}' is not a host under 'hosts' ({', '.join(sorted(hosts))})")
        pr = {r: over.get(r, roles[r]) for r in ROLES}
        if len(set(pr.values())) == 1:
            raise HostsError(f"{path}: pairs.{name}: all three on host '{pr['master']}': place one process elsewhere")
        pair_roles.append(pr)
        used |= set(pr.values())
    unknown_pairs = sorted(set(placed) - set(pair_names or []))
    if unknown_pairs:
        raise HostsError(f"{path}: pairs.{unknown_pairs[0]}: not a pair of the config ({', '.join(pair_names)})")
    out = {"hosts": {n: hosts[n] for n in hosts if n in used}, "roles": {r: roles[r] for r in ROLES},
           "max_clock_offset_ms": float(bound)}
    if pair_names is not None:
        out["pairs"] = pair_roles
    return out


def peers_of(plan, role, roles=None):
    """The addresses of the other hosts of the run (of a pair: its `roles`); make_cyclonedds_xml.sh
    adds this host's own."""
    roles = roles or plan["roles"]
    me = roles[role]
    out = []
    for r in ROLES:
        a = plan["hosts"][roles[r]]["address"]
        if roles[r] != me and a not in out:
            out.append(a)
    return out


class _ConfigComposer(yaml.SafeLoader):
    """Composes YAML into nodes without PyYAML's YAML 1.1 typing, keeping each scalar's explicit tag
    (a scalar's text and whether it is quoted are what the nodes' loader reads)."""

    def compose_scalar_node(self, anchor):
        tag = self.peek_event().tag
        node = super().compose_scalar_node(anchor)
        node.explicit_tag = tag
        return node


YAML_NULLS = ("", "~", "null", "Null", "NULL")
MAX_CONFIG_DEPTH = 32  # config_limits.hpp kMaxConfigDepth
SEGMENT_RE = re.compile(r"[A-Za-z0-9_]+")


class CNode:
    """A config value as common/src/config/config_tree.hpp's ConfigNode: kind null, scalar, seq or
    map; a scalar's text and whether it was quoted (or tagged !!str: a string even if it reads as
    a number); a map's entries in file order, duplicates kept."""

    def __init__(self, kind, text="", quoted=False, items=None):
        self.kind, self.text, self.quoted, self.items = kind, text, quoted, items if items is not None else []


def _cnode(node, depth=0):
    if depth > MAX_CONFIG_DEPTH:
        raise HostsError(f"nests deeper than {MAX_CONFIG_DEPTH} levels")
    if node is None:
        return CNode("null")
    if isinstance(node, yaml.ScalarNode):
        tag = getattr(node, "explicit_tag", None)
        quoted = node.style is not None or tag in ("!", "tag:yaml.org,2002:str")
        if not quoted and node.value in YAML_NULLS:
            return CNode("null")
        return CNode("scalar", node.value, quoted)
    if isinstance(node, yaml.SequenceNode):
        return CNode("seq", items=[_cnode(e, depth + 1) for e in node.value])
    items = []
    for k, v in node.value:
        key = k.value if isinstance(k, yaml.ScalarNode) else "<non-scalar key>"
        items.append([key, _cnode(v, depth + 1)])
    return CNode("map", items=items)


def _compose(text):
    return _cnode(yaml.compose(text, Loader=_ConfigComposer))


def _merged(old, new):
    """An override's value at an existing entry: a map into a map is merged key by key (so a section
    keeps the keys the override does not name), anything else replaces."""
    if old is None or old.kind != "map" or new.kind != "map":
        return new
    keys = [k for k, _ in new.items]
    dup = next((k for i, k in enumerate(keys) if k in keys[:i]), None)
    if dup is not None:
        raise HostsError(f"duplicate key '{dup}' in the value")
    out = CNode("map", items=[list(e) for e in old.items])
    for k, v in new.items:
        e = next((e for e in out.items if e[0] == k), None)
        if e is None:
            out.items.append([k, v])
        else:
            e[1] = _merged(e[1], v)
    return out


def apply_sets(root, sets):
    """root after the --set overrides in order, as common/src/config/config_overrides.cpp applies them
    (key.path=value, the value YAML; a missing or empty section on the way becomes a map)."""
    for s in sets:
        key, eq, value_text = s.partition("=")
        key = key.strip(" \t")
        if not eq:
            raise HostsError(f"--set '{s}': must look like key.path=value")
        parts = key.split(".")
        if not all(SEGMENT_RE.fullmatch(p) for p in parts):
            raise HostsError(f"--set '{s}': the key must be dot-separated names like master.K1")
        try:
            value = _compose(value_text)
        except yaml.YAMLError as e:
            raise HostsError(f"--set '{s}': the value is not valid YAML ({e})")
        except HostsError as e:
            raise HostsError(f"--set '{s}': the value {e}")
        if root.kind == "null":
            root = CNode("map")
        if root.kind != "map":
            raise HostsError("the top level must be a map of sections")
        cur, path = root, []
        for p in parts[:-1]:
            path.append(p)
            e = next((e for e in cur.items if e[0] == p), None)
            if e is None:
                e = [p, CNode("null")]
                cur.items.append(e)
            if e[1].kind == "null":
                e[1] = CNode("map")
            elif e[1].kind != "map":
                raise HostsError(f"{'.'.join(path)}: is not a section, cannot set {key} (from --set {s})")
            cur = e[1]
        e = next((e for e in cur.items if e[0] == parts[-1]), None)
        if e is None:
            cur.items.append([parts[-1], value])
        else:
            try:
                e[1] = _merged(e[1], value)
            except HostsError as err:
                raise HostsError(f"--set '{s}': {err}")
    return root


def resolved_config(config, sets):
    """The config file's tree after the --set overrides, as the nodes' loader sees it: YAML 1.2
    scalars as written (010 stays '010', read as ten by the reader), quoted or not."""
    try:
        with open(config) as f:
            text = f.read()
    except OSError as e:
        raise HostsError(f"{config}: cannot read the config: {e.strerror}")
    try:
        root = _compose(text)
    except yaml.YAMLError as e:
        raise HostsError(f"{config}: not valid YAML: {e}")
    except HostsError as e:
        raise HostsError(f"{config}: {e}")
    try:
        return apply_sets(root, sets)
    except HostsError as e:
        raise HostsError(f"{config}: {e}")


def _lookup(node, key_path):
    """(the entry at key_path or None when it or a section on the way is absent or empty). A
    duplicate key or a section that is no map is refused, as the nodes' reader does."""
    path = []
    for k in key_path.split("."):
        if node is None or node.kind == "null":
            return None
        if node.kind != "map":
            where = ".".join(path) or "the top level"
            raise HostsError(f"{where}: expected a section (a map of keys), got a {node.kind}")
        path.append(k)
        found = [v for key, v in node.items if key == k]
        if len(found) > 1:
            raise HostsError(f"{'.'.join(path)}: duplicate key")
        node = found[0] if found else None
    return node


def _describe(n):
    if n.kind == "scalar":
        return f"the string '{n.text}'" if n.quoted else f"'{n.text}'"
    return {"null": "an empty value", "seq": "a list", "map": "a map"}[n.kind]


def config_int(root, key_path, default):
    """An int field as config_reader.cpp reads it: an unquoted decimal integer (a leading zero too)."""
    n = _lookup(root, key_path)
    if n is None:
        return default
    if n.kind != "scalar" or n.quoted or not DECIMAL_INT_RE.fullmatch(n.text):
        raise HostsError(f"{key_path}: expected an integer, got {_describe(n)}")
    return int(n.text, 10)


def config_float(root, key_path, default):
    """A number field as config_reader.cpp reads it (strtod of an unquoted scalar, finite); a hex
    float, which strtod also reads, is refused here."""
    n = _lookup(root, key_path)
    if n is None:
        return default
    if n.kind != "scalar" or n.quoted:
        raise HostsError(f"{key_path}: expected a number, got {_describe(n)}")
    if NON_FINITE_RE.fullmatch(n.text):
        raise HostsError(f"{key_path}: must be a finite number (got {n.text})")
    v = parse_decimal(n.text)
    if v is None:
        raise HostsError(f"{key_path}: run_hosts.sh needs a decimal number, got '{n.text}'")
    return v


def run_domain(config, sets):
    """dds.domain of the config file after the --set overrides: the domain the nodes will use."""
    root = resolved_config(config, sets)
    try:
        domain = config_int(root, "dds.domain", 0)
    except HostsError as e:
        raise HostsError(f"{config}: {e}")
    if not 0 <= domain <= 232:
        raise HostsError(f"{config}: dds.domain: run_hosts.sh needs a domain in 0..232 (Cyclone's default port "
                         f"mapping), got {domain}")
    return domain


def run_duration(config, sets, duration):
    """The run's duration in s: duration (the --duration option, checked) or run.duration_s of the
    config file after the --set overrides."""
    if duration is not None:
        v = parse_decimal(duration) if isinstance(duration, str) else duration
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not 0 < v <= MAX_DURATION_S:
            raise HostsError(f"--duration must be a finite number in (0, {MAX_DURATION_S:g}] s (got {duration!r})")
        return float(v)
    root = resolved_config(config, sets)
    try:
        total = config_float(root, "run.duration_s", 60.0)
    except HostsError as e:
        raise HostsError(f"{config}: {e}")
    if not 0 < total <= MAX_DURATION_S:
        raise HostsError(f"{config}: run.duration_s: must be in (0, {MAX_DURATION_S:g}] s (got {total:g})")
    return total


def run_parameters(config, sets, duration):
    return run_domain(config, sets), run_duration(config, sets, duration)


def cyclone_ports(domain, max_participant_index=50):
    """UDP ports of a domain with Cyclone's default mapping (base 7400, domain gain 250,
    participant gain 2, offsets d0=0 d1=10 d2=1 d3=11) and ParticipantIndex auto up to
    MaxAutoParticipantIndex (config/cyclonedds/unicast_template.xml): [lo, hi] inclusive."""
    lo = 7400 + 250 * domain
    return lo, lo + 11 + 2 * max_participant_index


def udp_ports_bound(proc_net_udp_text):
    """Local ports of the UDP sockets in /proc/net/udp{,6} text."""
    ports = set()
    for line in proc_net_udp_text.splitlines():
        f = line.split()
        if len(f) > 2 and ":" in f[1] and f[0].endswith(":"):
            ports.add(int(f[1].rsplit(":", 1)[1], 16))
    return ports


class Session:
    """`REACH bash -s` on one host: lines in on stdin, answers read back with a deadline."""

    def __init__(self, reach, timeout_s):
        self.reach = reach
        self.timeout_s = timeout_s
        self.buf = b""
        try:
            self.p = subprocess.Popen(reach + ["bash", "-s"], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                      stderr=subprocess.PIPE)
        except OSError as e:
            raise HostsError(f"reach command '{shlex.join(reach)}': {e.strerror}")
        self.send("export LC_ALL=C")

    def send(self, line):
        try:
            self.p.stdin.write(line.encode() + b"\n")
            self.p.stdin.flush()
        except BrokenPipeError:
            raise HostsError(f"reach command '{shlex.join(self.reach)}' ended: {self._stderr()}")

    def _stderr(self):
        try:
            self.p.kill()
            return self.p.communicate(timeout=5)[1].decode(errors="replace").strip()[-300:] or "(no message)"
        except (subprocess.TimeoutExpired, ValueError):
            return "(no message)"

    def readline(self):
        deadline = time.monotonic() + self.timeout_s
        while b"\n" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise HostsError(f"reach command '{shlex.join(self.reach)}': no answer within {self.timeout_s:g} s")
            r, _, _ = select.select([self.p.stdout], [], [], left)
            if r:
                chunk = os.read(self.p.stdout.fileno(), 65536)
                if not chunk:
                    raise HostsError(f"reach command '{shlex.join(self.reach)}' ended: {self._stderr()}")
                self.buf += chunk
        line, _, self.buf = self.buf.partition(b"\n")
        return line.decode(errors="replace")

    def abort(self):
        self.p.kill()
        self.p.wait()
        for f in (self.p.stdin, self.p.stdout, self.p.stderr):
            f.close()

    def close(self):
        try:
            self.p.stdin.write(b"exit 0\n")
            self.p.stdin.close()
        except BrokenPipeError:
            pass
        try:
            self.p.wait(timeout=self.timeout_s)
        except subprocess.TimeoutExpired:
            self.p.kill()
            self.p.wait()
        self.p.stdout.close()
        self.p.stderr.close()


def parse_epoch_ns(text):
    """'1765771234.123456' (EPOCHREALTIME; date +%s.%N) -> ns."""
    m = re.match(r"^\s*([0-9]+)[.,]([0-9]{1,9})\s*$", text)
    if not m:
        raise HostsError(f"clock reading '{text.strip()}' is not seconds.fraction")
    return int(m.group(1)) * 1_000_000_000 + int(m.group(2).ljust(9, "0"))


CLOCK_ASK = "printf '%s\\n' \"${EPOCHREALTIME:-$(date +%s.%N)}\""


def measure_clock(session, rounds):
    """Offset of the host's CLOCK_REALTIME against ours from `rounds` round trips: for each,
    offset = remote - (t_send + t_recv) / 2; the sample with the smallest round trip is kept. The
    true offset lies within rtt/2 of it (the reading happened between send and receive), plus the
    clock's resolution (1 us for EPOCHREALTIME)."""
    session.send(CLOCK_ASK)  # the first answer includes the shell's start-up: not a sample
    session.readline()
    if rounds < 1:
        raise HostsError(f"the clock needs at least one round trip (got {rounds})")
    best = None
    for _ in range(rounds):
        t0 = time.time_ns()
        session.send(CLOCK_ASK)
        remote = parse_epoch_ns(session.readline())
        t1 = time.time_ns()
        sample = (t1 - t0, remote - (t0 + t1) / 2.0)
        if best is None or sample[0] < best[0]:
            best = sample
    rtt, off = best
    return {"offset_ms": off * 1e-6, "rtt_ms": rtt * 1e-6, "uncertainty_ms": rtt * 0.5e-6 + 1e-3, "rounds": rounds}


def clock_problem(clock, bound_ms):
    """The refusal message when the offset may exceed the bound (|offset| + uncertainty > bound), else ''."""
    if abs(clock["offset_ms"]) + clock["uncertainty_ms"] <= bound_ms:
        return ""
    return (f"clock offset {clock['offset_ms']:+.3f} ms (+-{clock['uncertainty_ms']:.3f}) may exceed "
            f"max_clock_offset_ms {bound_ms:g}: synchronise the clocks (chrony, PTP)")


# The checkout's commit and the sha256 of its uncommitted changes to tracked files, the same
# commands here and on every host.
GIT_LINES = ["echo \"commit=$(git rev-parse HEAD 2>/dev/null)\"",
             "echo \"diff=$(git diff HEAD --binary 2>/dev/null | sha256sum | cut -c1-64)\""]


def git_state(repo):
    """(commit, diff hash) of this host's checkout."""
    out = subprocess.run(["bash", "-c", "\n".join(GIT_LINES)], cwd=repo, capture_output=True, text=True).stdout
    facts = dict(line.partition("=")[::2] for line in out.splitlines())
    return facts.get("commit", ""), facts.get("diff", "")


def file_sha256(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()


def probe_script(host, roles, config_rel, external_arm=False):
    q = shlex.quote
    lines = [f"cd {q(host['repo'])} 2>/dev/null || {{ echo 'repo=missing'; exit 0; }}"] + GIT_LINES + [
             f"echo \"config=$(sha256sum < {q(config_rel)} 2>/dev/null | cut -c1-64)\""]
    binaries = list(roles) + (["arm"] if external_arm and ("master" in roles or "slave" in roles) else [])
    for r in binaries:
        b = os.path.join(host["build_dir"], BINARIES[r])
        lines.append(f"[ -x {q(b)} ] && echo 'bin_ok={r}' || echo 'bin_missing={r}'")
    lines += ["echo @udp", "cat /proc/net/udp /proc/net/udp6 2>/dev/null", "echo @end"]
    return lines


def check_hosts(plan, repo, config_rel, domain, rounds, timeout_s, external_arm=False):
    """(report for HOSTS.json, list of problems)."""
    problems = []
    commit, diff = git_state(repo)
    config_sha = file_sha256(os.path.join(repo, config_rel))
    lo, hi = cyclone_ports(domain)
    bound = plan["max_clock_offset_ms"]
    report = {"launcher": {"hostname": socket.gethostname(), "repo": repo, "commit": commit},
              "max_clock_offset_ms": bound, "domain": domain, "udp_ports": [lo, hi], "hosts": {}}
    placements = plan.get("pairs") or [plan["roles"]]
    for name, host in plan["hosts"].items():
        roles = [r for r in ROLES if any(pr[r] == name for pr in placements)]
        entry = {"address": host["address"], "roles": roles, "reach": shlex.join(host["reach"])}
        report["hosts"][name] = entry
        try:
            s = Session(host["reach"], timeout_s)
            entry.update(measure_clock(s, rounds))
            for line in probe_script(host, roles, config_rel, external_arm):
                s.send(line)
            facts, udp = {}, []
            while True:
                line = s.readline()
                if line == "@udp":
                    while (line := s.readline()) != "@end":
                        udp.append(line)
                    break
                k, _, v = line.partition("=")
                facts.setdefault(k, []).append(v)
                if k == "repo":
                    break
            s.close()
        except HostsError as e:
            problems.append(f"host {name}: {e}")
            continue
        where = f"host {name} ({shlex.join(host['reach'])}, {host['repo']})"
        if facts.get("repo") == ["missing"]:
            problems.append(f"{where}: the repository path does not exist there")
            continue
        if clock_problem(entry, bound):
            problems.append(f"{where}: {clock_problem(entry, bound)}")
        if not commit or not facts["commit"][0]:
            problems.append(f"{where}: no git commit {'here' if not commit else 'there'}: the check needs git checkouts")
        elif facts["commit"][0] != commit:
            problems.append(f"{where}: git commit '{facts['commit'][0] or 'none'}' differs from this host's {commit}")
        elif facts["diff"][0] != diff:
            problems.append(f"{where}: uncommitted changes differ from this host's (git diff HEAD)")
        if facts["config"][0] != config_sha:
            problems.append(f"{where}: {config_rel} differs from this host's (sha256) or is missing")
        for r in facts.get("bin_missing", []):
            problems.append(f"{where}: {BINARIES[r]} not built in {host['build_dir']} "
                            f"(launch_scripts/build.sh --build-dir {host['build_dir']})")
        busy = sorted(p for p in udp_ports_bound("\n".join(udp)) if lo <= p <= hi)
        if busy:
            problems.append(f"{where}: UDP port(s) {', '.join(map(str, busy[:5]))} of domain {domain} "
                            f"({lo}-{hi}) in use: another DDS run on this domain? (--set dds.domain=N)")
    return report, problems


def shell_plan(plan, domain, total):
    q = shlex.quote
    out = [f"DOMAIN={domain}", f"TOTAL={q(format(total, 'g'))}",
           f"MAX_CLOCK_OFFSET_MS={q(format(plan['max_clock_offset_ms'], 'g'))}",
           "HOST_NAMES=(" + " ".join(q(n) for n in plan["hosts"]) + ")"]
    units = [("", plan["roles"])] + [(f"_{i}", pr) for i, pr in enumerate(plan.get("pairs") or [])]
    for sfx, roles in units:
        for r in ROLES:
            name = roles[r]
            h = plan["hosts"][name]
            v = r + sfx
            out += [f"HOST_{v}={q(name)}",
                    f"REACH_{v}=(" + " ".join(q(a) for a in h["reach"]) + ")",
                    f"ADDR_{v}={q(h['address'])}", f"IFACE_{v}={q(h['iface'])}", f"REPO_{v}={q(h['repo'])}",
                    f"BUILD_{v}={q(h['build_dir'])}", f"RUNS_{v}={q(h['runs_dir'])}",
                    f"PEERS_{v}=(" + " ".join(q(p) for p in peers_of(plan, r, roles)) + ")"]
    return "\n".join(out) + "\n"


def option_number(ap, name, text, lo, hi=None, unit=""):
    """A numeric option's value: a finite decimal number in (lo, hi] (hi None: > lo), else a usage
    error naming the option and the value."""
    v = parse_decimal(text)
    if v is None or not lo < v or (hi is not None and v > hi):
        want = f"in ({lo:g}, {hi:g}]" if hi is not None else f"> {lo:g}"
        ap.error(f"{name} must be a finite number {want}{unit} (got '{text}')")
    return v


def option_int(ap, name, text, lo, hi):
    if not DECIMAL_INT_RE.fullmatch(text) or not lo <= int(text, 10) <= hi:
        ap.error(f"{name} must be an integer in [{lo}, {hi}] (got '{text}')")
    return int(text, 10)


def pair_configs(path):
    """[(name, config path)] of pairs.json (launch_scripts/lib/pairs.py plan)."""
    try:
        with open(path) as f:
            pairs = json.load(f, parse_constant=lambda c: None)["pairs"]
        return [(p["name"], p["config"]) for p in pairs]
    except OSError as e:
        raise HostsError(f"--pairs-json {path}: cannot read: {e.strerror}")
    except (ValueError, KeyError, TypeError) as e:
        raise HostsError(f"--pairs-json {path}: not a pairs.json of lib/pairs.py plan ({e!r})")


def main():
    ap = teleop_cli.ArgumentParser(prog="hosts_file.py", description=__doc__.splitlines()[0])
    ap.add_argument("mode", choices=["plan", "check"])
    ap.add_argument("hosts")
    ap.add_argument("--repo", required=True, help="the launcher's repository")
    ap.add_argument("--config", required=True, help="experiment YAML inside --repo")
    ap.add_argument("--set", action="append", default=[], dest="sets")
    ap.add_argument("--duration", help=f"s, (0, {MAX_DURATION_S:g}]: overrides run.duration_s")
    ap.add_argument("--build-dir", default="build", help="default build_dir of the hosts")
    ap.add_argument("--max-clock-offset-ms", help="overrides the hosts file's max_clock_offset_ms (finite, > 0)")
    ap.add_argument("--rounds", default="10", help=f"clock round trips per host (1..{MAX_ROUNDS})")
    ap.add_argument("--timeout", default="30", help=f"s to wait for a host's answer ((0, {MAX_TIMEOUT_S:g}])")
    ap.add_argument("--out", help="check: HOSTS.json")
    ap.add_argument("--arm", choices=["simulated", "external"], default="simulated",
                    help="check: external also needs fake_arm_driver on the nodes' hosts")
    ap.add_argument("--pairs-json", help="OUT/pairs.json of a config with a pairs list (launch_scripts/lib/pairs.py)")
    args = ap.parse_args()
    duration = None if args.duration is None else option_number(ap, "--duration", args.duration, 0, MAX_DURATION_S,
                                                                unit=" s")
    max_offset = None
    if args.max_clock_offset_ms is not None:
        max_offset = option_number(ap, "--max-clock-offset-ms", args.max_clock_offset_ms, 0, unit=" ms")
    rounds = option_int(ap, "--rounds", args.rounds, 1, MAX_ROUNDS)
    timeout_s = option_number(ap, "--timeout", args.timeout, 0, MAX_TIMEOUT_S, unit=" s")
    repo = os.path.realpath(args.repo)
    prog = "run_hosts.sh"
    try:
        pairs = pair_configs(args.pairs_json) if args.pairs_json else None
        plan = load_hosts(args.hosts, repo, args.build_dir, None if pairs is None else [n for n, _ in pairs])
        if max_offset is not None:
            plan["max_clock_offset_ms"] = max_offset
        config = os.path.realpath(args.config)
        config_rel = os.path.relpath(config, repo)
        if config_rel.startswith(".."):
            raise HostsError(f"config '{config}' is not inside the repository {repo}: the hosts read it at the "
                             "same path in their checkout")
        total = run_duration(config, args.sets, duration)
        if not pairs:
            domain = run_domain(config, args.sets)
        else:  # the nodes read their pair's config (with the run's --set); the checks (UDP ports) are of one domain
            first = None
            for name, pair_config in pairs:
                d = run_domain(pair_config, args.sets)
                if first is None:
                    first, domain = name, d
                elif d != domain:
                    raise HostsError(f"{args.config}: pair '{name}': dds.domain {d} differs from pair '{first}''s "
                                     f"{domain}: run_hosts.sh runs every pair in one domain")
        if args.mode == "plan":
            sys.stdout.write(shell_plan(plan, domain, total) + f"CONFIG_REL={shlex.quote(config_rel)}\n")
            return teleop_cli.EXIT_OK
        report, problems = check_hosts(plan, repo, config_rel, domain, rounds, timeout_s, args.arm == "external")
        if args.out:
            try:
                with open(args.out, "w") as f:
                    json.dump(report, f, indent=2, allow_nan=False)  # merge_summaries reads strict JSON
                    f.write("\n")
            except OSError as e:
                raise HostsError(f"--out {args.out}: cannot write: {e.strerror}")
    except HostsError as e:
        teleop_cli.fail(prog, teleop_cli.EXIT_USAGE, str(e))
    for name, e in report["hosts"].items():
        if "offset_ms" in e:
            print(f"{prog}: host {name} ({', '.join(e['roles'])}): clock offset {e['offset_ms']:+.3f} ms "
                  f"+-{e['uncertainty_ms']:.3f} (min round trip {e['rtt_ms']:.3f} ms of {e['rounds']})")
    for p in problems:
        print(f"{prog}: {p}", file=sys.stderr)
    if problems:
        print(f"{prog}: {len(problems)} problem(s) found before the start: nothing started", file=sys.stderr)
        return teleop_cli.EXIT_USAGE
    return teleop_cli.EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
