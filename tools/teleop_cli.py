"""Command-line conventions of the Python tools, the same as the C++ programs'
(common/include/teleop/exit_codes.hpp, common/include/teleop/util/cli.hpp): a bad command line
prints `<prog>: usage error: <what>` and a pointer to --help and exits 1."""

import argparse
import sys

EXIT_OK, EXIT_USAGE, EXIT_RUNTIME, EXIT_FAULT, EXIT_PEER = 0, 1, 2, 3, 4


class ArgumentParser(argparse.ArgumentParser):
    """argparse with the project's usage-error message and exit status (argparse's own is 2)."""

    def error(self, message):
        sys.stderr.write(f"{self.prog}: usage error: {message}\n{self.prog}: see '{self.prog} --help'\n")
        sys.exit(EXIT_USAGE)


def fail(prog, code, message):
    """Prints `<prog>: error: <message>` on stderr and exits with `code`."""
    sys.stderr.write(f"{prog}: error: {message}\n")
    sys.exit(code)
