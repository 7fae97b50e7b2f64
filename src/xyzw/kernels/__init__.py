"""Kernels: each formula written once, on components, over any number system.

A kernel takes and returns tuples of components (a vector is a 3-tuple, a
quaternion ``(w, x, y, z)``, a 3x3 matrix a row-major 9-tuple, a 4x4 a
16-tuple) and uses only arithmetic operators and :mod:`xyzw.kernels.num`.
Kernels never check their input and never loop over a batch.
"""
