"""The one exception the wire layer raises.

`WireError` subclasses `ValueError` so generic input-validation handlers catch it too; `decode`
raises it, and nothing else, for any input that is not a valid message.
"""

from __future__ import annotations


class WireError(ValueError):
    """A payload, message or key that does not satisfy the wire schema."""
