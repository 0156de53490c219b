"""The config checks' shared pieces: :class:`ConfigError` and the "did you mean" hint.

Both :mod:`solver.study.scenes` (the scene checks) and :mod:`solver.study.paper_check` (the
claims' checks) raise these; they live here so that neither imports the other for them
(tests/test_imports.py keeps the study layer free of import cycles).
"""

from __future__ import annotations

import difflib

__all__ = ["ConfigError", "close_hint"]


class ConfigError(ValueError):
    """A config that cannot be expanded; the message names the key/scene and what is allowed."""


def close_hint(key, allowed) -> str:
    """' (did you mean 'x'?)' for the nearest allowed name (case-insensitive), or ''."""
    allowed = [str(a) for a in allowed]
    low = {a.lower(): a for a in allowed}
    k = str(key).lower()
    if k in low:
        return f" (did you mean {low[k]!r}?)"
    close = difflib.get_close_matches(k, list(low), n=1)
    return f" (did you mean {low[close[0]]!r}?)" if close else ""
