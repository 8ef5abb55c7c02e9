"""The one exception type that foampile shows to its user.

Anything raised as a ``FoampileError`` is an expected failure (a missing tool, a bad scene, a
compile error) that the command line prints as a single line, without a traceback; every other
exception is a bug and keeps its traceback.
"""

from __future__ import annotations


class FoampileError(Exception):
    """An expected failure; ``str(error)`` is a one-line message meant for the user."""
