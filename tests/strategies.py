"""The test suite uses the public strategies of xyzw.interop.testing."""

from hypothesis import strategies as st

from xyzw.interop.testing import TRICKY_ANGLES, quaternions, rotations, transforms
from xyzw.interop.testing import batch_shapes as _batch_shapes

batch_shapes = _batch_shapes()
angles = st.one_of(st.sampled_from(TRICKY_ANGLES), st.floats(-10, 10, allow_nan=False, allow_infinity=False))

__all__ = ["TRICKY_ANGLES", "angles", "batch_shapes", "quaternions", "rotations", "transforms"]
