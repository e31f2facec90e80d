"""planar-arm: kinematics and numerical inverse kinematics for the planar 3-DoF arm of sheet PS05.

The modules follow the sheet: :mod:`~planar_arm.transforms` (R and T),
:mod:`~planar_arm.arm` (forward kinematics and the Jacobian), :mod:`~planar_arm.pinv`
(pseudo-inverses), :mod:`~planar_arm.ik` (Newton and gradient descent),
:mod:`~planar_arm.closed_form` (exact solutions), :mod:`~planar_arm.sheet` (the sheet's numbers).
Radians inside; degrees only at the surface.
"""

from . import closed_form, ik, pinv, sheet, transforms
from .arm import PS05_ARM, Arm, Element, link, prismatic, revolute
from .ik import IKResult, gradient_descent, newton, solve, solve_batch
from .transforms import deg, rot, trans

__version__ = "0.1.0"
__all__ = ["Arm", "Element", "revolute", "prismatic", "link", "PS05_ARM", "IKResult", "newton",
           "gradient_descent", "solve", "solve_batch", "deg", "rot", "trans", "transforms", "pinv",
           "ik", "closed_form", "sheet"]
