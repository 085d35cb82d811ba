"""``python -m drake_vs.cli``: the ``drake-vs`` command."""

from drake_vs.cli import command_line

command_line()
