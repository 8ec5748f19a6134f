"""Results as JSON: what every summary and figure writes.

`plain` turns numpy scalars and arrays, tuples and dataclasses into plain
JSON values (a non-finite float becomes null), so that a result serialises
the same way wherever it is written.
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np


def plain(obj):
    """obj with numpy values, tuples and dataclasses as JSON-ready Python."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return plain(dataclasses.asdict(obj))
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        return plain(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj
