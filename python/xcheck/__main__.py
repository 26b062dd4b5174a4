from . import _console

_console()
