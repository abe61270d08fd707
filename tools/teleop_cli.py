"""Command-line conventions of the Python tools, the same as the C++ programs'
(common/include/teleop/exit_codes.hpp, common/include/teleop/util/cli.hpp): a bad command line
prints `<prog>: usage error: <what>` and a pointer to --help and exits 1. An option is spelled in
full (no abbreviations: `--fig` is not `--figures`), and an option that takes one value may be given
once (`--format png --format svg` is refused, not the last kept); options declared with
action="append" (--set) stay repeatable."""

import argparse
import sys

EXIT_OK, EXIT_USAGE, EXIT_RUNTIME, EXIT_FAULT, EXIT_PEER = 0, 1, 2, 3, 4


class _StoreOnce(argparse._StoreAction):
    """argparse's default "store" action, refusing a second occurrence of the same option."""

    def __call__(self, parser, namespace, values, option_string=None):
        if option_string is not None:
            seen = parser._teleop_seen
            if self.dest in seen:
                parser.error(f"{option_string} given twice (give it once; it takes one value)"
                             if seen[self.dest] == option_string else
                             f"{option_string} and {seen[self.dest]} are the same option, given twice (give it once)")
            seen[self.dest] = option_string
        super().__call__(parser, namespace, values, option_string)


class ArgumentParser(argparse.ArgumentParser):
    """argparse with the project's usage-error message and exit status (argparse's own is 2), no
    abbreviated options and single-valued options given at most once."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)
        self.register("action", None, _StoreOnce)
        self.register("action", "store", _StoreOnce)
        self._teleop_seen = {}

    def parse_known_args(self, args=None, namespace=None):
        self._teleop_seen = {}  # per parse: a parser may parse several command lines
        return super().parse_known_args(args, namespace)

    def error(self, message):
        sys.stderr.write(f"{self.prog}: usage error: {message}\n{self.prog}: see '{self.prog} --help'\n")
        sys.exit(EXIT_USAGE)


def fail(prog, code, message):
    """Prints `<prog>: error: <message>` on stderr and exits with `code`."""
    sys.stderr.write(f"{prog}: error: {message}\n")
    sys.exit(code)
