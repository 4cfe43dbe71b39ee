"""Merging config layers key by key (a leaf module: the loader and the older spellings both use it)."""

from __future__ import annotations

import copy
from typing import Any


def deep_merge(base: dict[str, Any], update: dict[str, Any]) -> dict[str, Any]:
    """``base`` with ``update`` merged in key by key, at any depth; a dotted key (``"motion.s1.knots"``) is
    the nested mapping it names, also where ``base`` does not hold its parents yet."""
    out = copy.deepcopy(base)
    for key, value in update.items():
        if isinstance(key, str) and "." in key:
            head, rest = key.split(".", 1)
            value, key = {rest: value}, head
        if isinstance(value, dict):
            out[key] = deep_merge(out[key] if isinstance(out.get(key), dict) else {}, value)
        else:
            out[key] = copy.deepcopy(value)
    return out
