"""granphon's own exception type.

Every check on user input raises :class:`GranphonError`, a :class:`ValueError`,
whose message names the problem and the fix.
"""

from __future__ import annotations

__all__ = ["GranphonError"]


class GranphonError(ValueError):
    """Bad input to granphon: the message says what is wrong and how to fix it."""
