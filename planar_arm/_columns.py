"""The two number types the solvers' kernels run on.

The kinematics walk, the Jacobian, the pseudo-inverse steps and the IK loop are written
once over *columns*: a column holds one number per configuration, and is either a Python
float (a single start) or a 1-D array (many starts at once). Arithmetic operators work on
both; the few functions that differ are gathered here, in :data:`FLOATS` and :data:`ARRAYS`.

Why floats: for one start numpy spends ~0.3 µs on every call whatever the size of its
arrays, which made one Newton iteration cost ~45 µs; on floats it costs a few µs. For
many starts the arrays carry the work, one call per column and operation.
"""

import math
from types import SimpleNamespace

import numpy as np


def _cos(a):
    return math.cos(a) if -math.inf < a < math.inf else math.nan   # numpy's nan, not math's ValueError


def _sin(a):
    return math.sin(a) if -math.inf < a < math.inf else math.nan


def _divide(a, b):
    """a / b with IEEE results (±inf, nan) where Python would raise ZeroDivisionError."""
    if b:
        return a / b
    if a != a or a == 0:
        return math.nan
    return math.copysign(math.inf, a) * math.copysign(1.0, b)


#: One configuration: every column is a Python float, every mask a bool.
FLOATS = SimpleNamespace(cos=_cos, sin=_sin, sqrt=math.sqrt, divide=_divide, maximum=max, minimum=min,
                         where=lambda c, a, b: a if c else b, not_=lambda a: not a, any=bool, all=bool)


def _any(mask):
    return mask.any() if isinstance(mask, np.ndarray) else bool(mask)   # the method: no dispatch overhead


def _all(mask):
    return mask.all() if isinstance(mask, np.ndarray) else bool(mask)


#: Many configurations: every column is a 1-D array, every mask a boolean array (or a bool).
ARRAYS = SimpleNamespace(cos=np.cos, sin=np.sin, sqrt=np.sqrt, divide=np.divide, maximum=np.maximum,
                         minimum=np.minimum, where=np.where, not_=np.logical_not, any=_any, all=_all)


def dot(u, v):
    """Σ_k u[k]·v[k] over two sequences of columns."""
    s = u[0] * v[0]
    for a, b in zip(u[1:], v[1:]):
        s = s + a * b
    return s


def stack(columns):
    """A sequence of columns (floats, arrays, or a mix broadcasting together) as one array (k, ...)."""
    return np.array(np.broadcast_arrays(*columns)) if len(columns) else np.empty((0,))
