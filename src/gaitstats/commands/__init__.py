"""Sub-commands of the ``gaitstats`` command-line tool.

Each module here defines ``NAME`` (the sub-command), ``HELP`` (one line),
``add_arguments(parser)`` and ``run(args) -> int`` (the exit code).  The modules
only parse arguments, call functions of the package and print; they hold no science.
A :class:`gaitstats.errors.GaitDataError` raised by ``run`` is printed by
:mod:`gaitstats.cli` as one line and gives exit code 1.
"""
