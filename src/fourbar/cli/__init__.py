"""The ``fourbar`` command line: simulate, draw, optimize, reproduce, study.

The parser (:mod:`fourbar.cli.parser`) holds every argument; each command is a module of
this package with a ``run(args)``, imported when that command runs. Every user error ends
in one line on stderr and exit status 2; never a traceback.
"""

from __future__ import annotations

import importlib
import sys
import warnings

from .. import interrupts
from ..errors import InfeasibleDesign, InputWarning, UsageError
from ..plugins import load_plugin, plugins_in_argv
from .parser import COMMANDS, build_parser

__all__ = ["build_parser", "main"]


def _show_warning(message, category, filename, lineno, file=None, line=None):
    """Input warnings as one line on stderr; others as Python shows them."""
    if issubclass(category, InputWarning):
        print(f"fourbar: warning: {message}", file=sys.stderr)
    else:
        _PYTHON_SHOWWARNING(message, category, filename, lineno, file, line)


_PYTHON_SHOWWARNING = warnings.showwarning


def main(argv=None):
    previous = interrupts.install()  # a Ctrl-C that Python swallows (in a callback) still ends the command
    try:
        with warnings.catch_warnings():
            warnings.showwarning = _show_warning
            warnings.simplefilter("always", InputWarning)
            code = _main(argv)
        if code == 0 and interrupts.received():  # swallowed after the command's last safe point
            print("fourbar: interrupted", file=sys.stderr)
            code = 130
        return code
    finally:
        interrupts.uninstall(previous, late=argv is None)  # the process's command: exit 130 if one comes now


def _compile_notice(args) -> None:
    """One line on stderr when the command will first compile the kernels (minutes on a
    fresh install: say so rather than look hung; :mod:`fourbar.compile_notice`). On a
    terminal only, as the progress bars: a script's or a test's stderr stays its own."""
    if not sys.stderr.isatty():
        return
    from ..compile_notice import notice
    from .common import _linkage

    try:
        linkage = _linkage(args)
    except UsageError:  # a file the command itself will refuse, with its own message
        return
    line = notice(args.command, linkage)
    if line:
        print(line, file=sys.stderr, flush=True)


def _command_in(argv):
    """The command ``argv`` names (its arguments are the only ones built), () for none
    (``fourbar --help``: the command names alone), None when unsure (all built)."""
    argv = [str(a) for a in argv]
    if not argv or argv[0] in ("-h", "--help"):
        return ()
    return argv[0] if argv[0] in COMMANDS else None


def _main(argv):
    try:
        for plugin in plugins_in_argv(sys.argv[1:] if argv is None else argv):
            load_plugin(plugin)  # before the parser: it reads the registry's names
        args = build_parser(_command_in(sys.argv[1:] if argv is None else argv)).parse_args(argv)
        _compile_notice(args)
        return importlib.import_module(f"{__name__}.{args.command}").run(args)
    except (UsageError, InfeasibleDesign) as e:
        print(f"fourbar: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("fourbar: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # e.g. piped into `head`
        sys.stderr.close()
        return 0
    except OSError as e:  # an output that cannot be written, a folder that cannot be made
        where = f"{e.filename}: " if e.filename else ""
        print(f"fourbar: error: {where}{e.strerror or e}", file=sys.stderr)
        return 2
