"""The data of one run directory: telemetry of the simulator or of both distributed sides, the
channel shaper's per-sample log, the true environment parameters and the run's config.yaml, with
column look-up by name."""

import json
import os
import re
import sys

import numpy as np
import yaml

from .csv_table import CsvError, read_csv_table

SHAPER_TEXT_COLUMNS = ("direction",)


class RunDataError(Exception):
    """RUN_DIR holds no usable telemetry."""


def warn(message):
    print(f"plot_run: warning: {message}", file=sys.stderr)


class TelemetrySource:
    """One telemetry.csv: its label ('sim', 'master' or 'slave'), its own time axis t and its columns."""

    def __init__(self, label, path):
        self.label = label
        self.path = path
        self.columns, note = read_csv_table(path)
        if note:
            warn(note)
        if "t" not in self.columns:
            raise RunDataError(f"{path} has no 't' column (header: {', '.join(self.columns)})")
        self.t = self.columns["t"]

    def finite_count(self, name):
        column = self.columns.get(name)
        return 0 if column is None else int(np.count_nonzero(np.isfinite(column)))


class RunData:
    """Telemetry columns, looked up by name across the sources; absent names are recorded once."""

    def __init__(self, run_dir):
        self.run_dir = run_dir
        self.sources = self._load_sources(run_dir)
        self.missing = set()
        self.shaper = self._load_shaper(os.path.join(run_dir, "shaper", "delays.csv"))
        self.theta_ext_true = self._load_theta_ext_true()
        self.config = self._load_config()

    @staticmethod
    def _load_sources(run_dir):
        if not os.path.isdir(run_dir):
            raise RunDataError(f"{run_dir} is not a directory")
        single = os.path.join(run_dir, "telemetry.csv")
        if os.path.isfile(single):
            candidates = [("sim", single)]
        else:
            candidates = [(side, os.path.join(run_dir, side, "telemetry.csv")) for side in ("master", "slave")]
            present = [(side, path) for side, path in candidates if os.path.isfile(path)]
            if not present:
                raise RunDataError(
                    f"{run_dir} has no telemetry: expected telemetry.csv (simulator run) or "
                    "master/telemetry.csv and slave/telemetry.csv (distributed run)")
            for side, path in candidates:
                if (side, path) not in present:
                    warn(f"{path} is missing; plotting the {present[0][0]} side only")
            candidates = present
        sources = []
        for label, path in candidates:
            try:
                source = TelemetrySource(label, path)
            except CsvError as err:
                raise RunDataError(str(err)) from err
            if source.t.size == 0:
                warn(f"{path} has a header but no rows")
                continue
            sources.append(source)
        if not sources:
            raise RunDataError(f"{run_dir}: telemetry files have no data rows")
        return sources

    def _load_shaper(self, path):
        if not os.path.isfile(path):
            return None
        try:
            columns, note = read_csv_table(path, text_columns=SHAPER_TEXT_COLUMNS)
        except CsvError as err:
            warn(f"ignoring the shaper log: {err}")
            return None
        if note:
            warn(note)
        needed = ("direction", "due", "release")
        absent = [name for name in needed if name not in columns]
        if absent:
            warn(f"{path} lacks column(s) {', '.join(absent)}; shaper release error not plotted")
            return None
        columns["direction"] = np.char.strip(columns["direction"].astype(str))
        return columns

    def _run_files(self, name, subfolders):
        """Paths of RUN/<sub>/<name> that exist, in the order of `subfolders` ('' is RUN itself)."""
        paths = [os.path.join(self.run_dir, sub, name) for sub in subfolders]
        return [path for path in paths if os.path.isfile(path)]

    def _load_theta_ext_true(self):
        """[B, K, C] from summary.json's 'theta_ext_true' (a list or a {B, K, C} object), else None."""
        for path in self._run_files("summary.json", ("", "slave", "master")):
            try:
                with open(path, "r", encoding="utf-8") as handle:
                    value = json.load(handle).get("theta_ext_true")
            except (OSError, ValueError, AttributeError) as err:
                warn(f"cannot read theta_ext_true from {path}: {err}")
                return None
            if value is None:
                continue
            if isinstance(value, dict):
                value = [value.get(key) for key in ("B", "K", "C")]
            try:
                triple = [float(v) for v in value]
            except (TypeError, ValueError):
                triple = []
            if len(triple) != 3:
                warn(f"{path}: theta_ext_true should be [B, K, C], got {value!r}; true values not drawn")
                return None
            return triple
        return None

    def _load_config(self):
        """The experiment config (a dict) from RUN/config.yaml, else master/ or slave/; None if absent."""
        for path in self._run_files("config.yaml", ("", "master", "slave")):
            try:
                with open(path, "r", encoding="utf-8") as handle:
                    config = yaml.safe_load(handle)
            except (OSError, yaml.YAMLError) as err:
                warn(f"cannot read {path}: {err}; values from the config not drawn")
                return None
            if not isinstance(config, dict):
                warn(f"{path} is not a mapping of sections; values from the config not drawn")
                return None
            return config
        return None

    def config_value(self, key_path):
        """The config value at a dotted key path (e.g. 'controller.type'), or None."""
        node = self.config
        for key in key_path.split("."):
            if not isinstance(node, dict) or key not in node:
                return None
            node = node[key]
        return node

    def indices(self, name):
        """Sorted k of the columns name_k (e.g. q_m_1, q_m_2) in any source."""
        pattern = re.compile(re.escape(name) + r"_(\d+)$")
        found = set()
        for source in self.sources:
            for column in source.columns:
                match = pattern.match(column)
                if match:
                    found.add(int(match.group(1)))
        return sorted(found)

    def joint_indices(self):
        """The joints 1..n the telemetry has columns for (q_m_k or q_s_k), any n; (1, 2) when none."""
        found = sorted(set(self.indices("q_m")) | set(self.indices("q_s")))
        return tuple(found) if found else (1, 2)

    def has_finite(self, name):
        """True when some source holds `name` with at least one finite value (records nothing)."""
        return any(source.finite_count(name) > 0 for source in self.sources)

    def has(self, name):
        return any(name in source.columns for source in self.sources)

    def series(self, name):
        """(t, values) of the source that holds `name` with the most finite values, or None (recorded)."""
        holders = [source for source in self.sources if name in source.columns]
        if not holders:
            self.missing.add(name)
            return None
        best = max(holders, key=lambda source: source.finite_count(name))
        return best.t, best.columns[name]

    def time_span(self):
        starts = [float(np.nanmin(s.t)) for s in self.sources if np.isfinite(s.t).any()]
        ends = [float(np.nanmax(s.t)) for s in self.sources if np.isfinite(s.t).any()]
        if not starts:
            return 0.0, 0.0
        return min(starts), max(ends)

    def name(self):
        """The run folder's name, for figure titles."""
        return os.path.basename(os.path.normpath(os.path.abspath(self.run_dir)))

    def layout(self):
        return "+".join(source.label for source in self.sources)
