"""Central differences: the independent route every analytic derivative here is checked against."""

import numpy as np

from ._validate import as_finite, as_float, positive

__all__ = ["central_differences"]


def central_differences(f, x, h=1e-6):
    r"""Derivative of `f` at `x` by central differences, :math:`(f(x + h u_i) - f(x - h u_i)) / 2h`.

    Parameters
    ----------
    f : callable
        Maps arrays of shape (..., n) to shape (..., m) (a Jacobian results) or to (...)
        (a gradient results), batched over the leading axes.
    x : array_like, shape (..., n)
    h : float, default 1e-6

    Returns
    -------
    D : ndarray, shape (..., m, n) or (..., n)
        Column i is the derivative along :math:`x_i`. The error is O(h²) plus rounding of about
        ε·|f|/h (ε the float precision): some 1e-9 for this arm at the default h.

    Examples
    --------
    >>> central_differences(lambda x: x[..., 0] ** 2 * x[..., 1], [3.0, 2.0]).round(6)
    array([12.,  9.])
    """
    if not callable(f):
        raise ValueError(f"f must be a function of x, got {f!r}")
    x, h = as_finite(x, "x"), positive(h, "h")
    if x.ndim == 0 or x.shape[-1] == 0:
        raise ValueError(f"x must have shape (..., n) with n >= 1, got {x.shape} (a number x: pass [x])")
    if np.any(x + h == x - h):      # then f(x + h u_i) - f(x - h u_i) is 0 and so is the "derivative"
        raise ValueError(f"h = {h:g} is too small for x = {x}: x ± h round to the same number")
    steps = h * np.eye(x.shape[-1])
    cols = [(as_float(f(x + u), "f(x)") - as_float(f(x - u), "f(x)")) / (2 * h) for u in steps]
    return np.stack(cols, axis=-1)
