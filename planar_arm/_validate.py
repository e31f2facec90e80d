"""Input checks shared by the public functions: each raises ValueError quoting what it got."""

from collections.abc import Hashable

import numpy as np


def _show(x):
    x = np.asarray(x)
    return repr(x.item()) if x.ndim == 0 else np.array2string(x, threshold=8, precision=4)


def as_float(x, name):
    """`x` as a float array (NaN and inf allowed); ValueError naming `name` if it is not numeric.

    The check the inner steps of the solvers make: cheap, for arrays they mostly get from a
    checked caller. Booleans, text and complex numbers are not numbers here."""
    try:
        a = np.asarray(x)
        if a.dtype.kind in "bcSUV":
            raise TypeError
        if a.dtype == object:                 # e.g. sympy numbers; float() refuses None and complex
            a = np.array([float(v) for v in a.flat]).reshape(a.shape)
        return a.astype(float, copy=False)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of numbers, got {x!r}") from None
    except OverflowError:                     # a Python int too large for a float, as 10**400
        raise ValueError(f"{name} must be a number within float's range (±1.8e308), got {x!r}") from None


def as_finite(x, name):
    """`x` as a float array; ValueError naming `name` if it is not numeric or not finite."""
    a = as_float(x, name)
    if not np.isfinite(a).all():
        raise ValueError(f"{name} must be finite, got {_show(a)}")
    return a


def as_vectors(x, name, n, check=as_finite):
    """`x` as a float array of shape (..., n), finite (or as `check` takes it, e.g. as_float)."""
    a = check(x, name)
    if a.ndim == 0 or a.shape[-1] != n:
        raise ValueError(f"{name} must have shape (..., {n}), got {a.shape}")
    return a


def as_vector(x, name, n):
    """`x` as one finite float vector, shape (n,)."""
    a = as_finite(x, name)
    if a.shape != (n,):
        raise ValueError(f"{name} must have shape ({n},), got {a.shape}")
    return a


def as_matrices(x, name):
    """`x` as a finite float array of shape (..., m, n)."""
    a = as_finite(x, name)
    if a.ndim < 2 or 0 in a.shape[-2:]:
        raise ValueError(f"{name} must have shape (..., m, n) with m, n >= 1, got {a.shape}")
    return a


def scalar(x, name):
    """A single finite float."""
    a = as_finite(x, name)
    if a.ndim != 0:
        raise ValueError(f"{name} must be a single number, got shape {a.shape}")
    return float(a)


def positive(x, name):
    """A finite float > 0."""
    a = as_finite(x, name)
    if a.ndim != 0 or not a > 0:
        raise ValueError(f"{name} must be a single number > 0, got {_show(a)}")
    return float(a)


def non_negative(x, name):
    """A finite float >= 0."""
    a = as_finite(x, name)
    if a.ndim != 0 or not a >= 0:
        raise ValueError(f"{name} must be a single number >= 0, got {_show(a)}")
    return float(a)


def count(x, name, minimum=0, maximum=np.inf):
    """An int in [minimum, maximum]."""
    if isinstance(x, bool) or not isinstance(x, (int, np.integer)) or not minimum <= x <= maximum:
        bounds = f">= {minimum}" if maximum == np.inf else f"in {minimum} … {maximum}"
        raise ValueError(f"{name} must be an integer {bounds}, got {x!r}")
    return int(x)


def texts(x, name):
    """A non-empty sequence of str (None entries allowed: no text), as a tuple."""
    if not (isinstance(x, (list, tuple)) and x and all(v is None or isinstance(v, str) for v in x)):
        raise ValueError(f"{name} must be a non-empty sequence of str, got {x!r}")
    return tuple(x)


def choice(x, name, options):
    """One of `options`."""
    if not (isinstance(x, Hashable) and x in options):     # (an array is not: `in` would fail)
        raise ValueError(f"{name} must be one of {', '.join(map(repr, options))}, got {x!r}")
    return x
