"""Coordinate spaces: a tree of named frames under a root (API §6).

Each frame stores its pose in its parent, ``T_parent_child`` (local → parent:
"scale, rotate, translate"). ``transform(a, b)`` is ``T_a_b``, which maps
coordinates in ``b`` to ``a`` through their lowest common ancestor: up from
``b`` to the ancestor, then down to ``a`` (the course's "via the world").

>>> import numpy as np, xyzw as xw
>>> g = xw.FrameGraph()
>>> g.add("car", parent="world", T_parent_child=xw.Transform.from_translation([10, 0, 0]))
>>> g.add("wheel", parent="car", T_parent_child=xw.Transform.from_translation([0, 1, 0]))
>>> g.apply_points([0, 0, 0], frm="wheel", to="world")
array([10.,  1.,  0.])
>>> g.path("wheel", "world")
['wheel', 'car', 'world']
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

from xyzw.errors import FrameMismatchError, XyzwError
from xyzw.types.rotation import Rotation
from xyzw.types.transform import Transform


class UnknownFrameError(XyzwError, KeyError):
    """A frame name that the graph does not hold."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class FrameGraph:
    """A tree of named coordinate frames; poses may be batches that broadcast.

    World poses are cached; ``set`` invalidates only the frame it changes and
    that frame's descendants.
    """

    def __init__(self, root: str = "world") -> None:
        if not isinstance(root, str) or not root:
            raise TypeError(f"`root` must be a non-empty frame name, got {root!r}")
        self.root = root
        self._parent: dict[str, str | None] = {root: None}
        self._children: dict[str, dict[str, None]] = {root: {}}
        self._local: dict[str, Transform] = {root: Transform.identity()}
        self._world: dict[str, Transform] = {root: Transform.identity()}

    # --- structure ---------------------------------------------------------------
    def _require(self, name: str, role: str = "frame") -> None:
        if name not in self._parent:
            known = ", ".join(repr(k) for k in list(self._parent)[:8])
            more = " ..." if len(self._parent) > 8 else ""
            raise UnknownFrameError(f"unknown {role} {name!r}; the graph has {known}{more}")

    def _pose(self, name: str, parent: str, T: Any) -> Transform:
        if T is None:
            return Transform.identity()
        if isinstance(T, Rotation):
            T = Transform.from_rotation(T).with_frames(T.to, T.frm)
        elif not isinstance(T, Transform):
            T = Transform.from_matrix(T)
        if (T.to is not None and T.to != parent) or (T.frm is not None and T.frm != name):
            raise FrameMismatchError(
                f"the pose of {name!r} in {parent!r} must be T_{parent}_{name}, got one tagged to={T.to!r}, frm={T.frm!r}"
            )
        pose: Transform = T.with_frames(None, None)
        return pose

    def add(self, name: str, *, parent: str | None, T_parent_child: Any = None) -> None:
        """Add frame ``name`` under ``parent`` with pose ``T_parent_child`` (identity if omitted)."""
        if not isinstance(name, str) or not name:
            raise TypeError(f"`name` must be a non-empty string, got {name!r}")
        if name in self._parent:
            raise XyzwError(f"frame {name!r} already exists (child of {self._parent[name]!r}); use set() to move it")
        if parent is None:
            raise XyzwError(f"cannot add {name!r} as a second root: the graph's root is {self.root!r}; give parent=")
        self._require(parent, "parent")
        self._local[name] = self._pose(name, parent, T_parent_child)
        self._parent[name] = parent
        self._children[name] = {}
        self._children[parent][name] = None

    def set(self, name: str, T_parent_child: Any, *, parent: str | None = None) -> None:
        """Replace the pose of ``name`` (and optionally move it under ``parent``)."""
        self._require(name)
        if name == self.root:
            raise XyzwError(f"the root frame {self.root!r} has no pose to set")
        new_parent = self._parent[name] if parent is None else parent
        if new_parent is None:  # only the root has no parent, and it was refused above
            raise XyzwError(f"frame {name!r} has no parent")
        self._require(new_parent, "parent")
        if parent is not None and parent != self._parent[name]:
            chain = self.ancestors(new_parent)
            if new_parent == name or name in chain:
                cycle = [new_parent, *chain[: chain.index(name) + 1], new_parent] if name in chain else [name, name]
                raise XyzwError(f"moving {name!r} under {new_parent!r} would make a cycle: {' -> '.join(repr(c) for c in cycle)}")
        pose = self._pose(name, new_parent, T_parent_child)
        old = self._parent[name]
        if old is not None and new_parent != old:
            del self._children[old][name]
            self._children[new_parent][name] = None
            self._parent[name] = new_parent
        self._local[name] = pose
        self._invalidate(name)

    def remove(self, name: str, *, recursive: bool = False) -> None:
        """Remove a frame; one with children needs ``recursive=True`` (its subtree goes too)."""
        self._require(name)
        if name == self.root:
            raise XyzwError(f"cannot remove the root frame {self.root!r}")
        kids = list(self._children[name])
        if kids and not recursive:
            raise XyzwError(f"frame {name!r} has children {kids}; pass recursive=True to remove them too")
        for k in kids:
            self.remove(k, recursive=True)
        parent = self._parent.pop(name)
        if parent is not None:
            del self._children[parent][name]
        del self._children[name]
        del self._local[name]
        self._world.pop(name, None)

    def _invalidate(self, name: str) -> None:
        stack = [name]
        while stack:
            n = stack.pop()
            if self._world.pop(n, None) is not None or n == name:
                stack.extend(self._children[n])

    # --- queries -----------------------------------------------------------------
    def __contains__(self, name: object) -> bool:
        return name in self._parent

    def __len__(self) -> int:
        return len(self._parent)

    def __iter__(self) -> Iterator[str]:
        return iter(self._parent)

    def parent(self, name: str) -> str | None:
        """The parent of ``name`` (None for the root)."""
        self._require(name)
        return self._parent[name]

    def children(self, name: str) -> list[str]:
        self._require(name)
        return list(self._children[name])

    def ancestors(self, name: str) -> list[str]:
        """The parents of ``name`` up to and including the root, nearest first."""
        self._require(name)
        out = []
        p = self._parent[name]
        while p is not None:
            out.append(p)
            p = self._parent[p]
        return out

    def local(self, name: str) -> Transform:
        """``T_parent_name``, tagged."""
        self._require(name)
        return self._local[name].with_frames(self._parent[name], name)

    def path(self, a: str, b: str) -> list[str]:
        """The frames from ``a`` to ``b`` through their lowest common ancestor."""
        up_a = [a, *self.ancestors(a)]
        up_b = [b, *self.ancestors(b)]
        common = next(x for x in up_a if x in set(up_b))
        down = up_b[: up_b.index(common)]
        return up_a[: up_a.index(common) + 1] + down[::-1]

    def _world_pose(self, name: str) -> Transform:
        cached = self._world.get(name)
        if cached is not None:
            return cached
        chain = [name]
        p = self._parent[name]
        while p is not None and p not in self._world:
            chain.append(p)
            p = self._parent[p]
        acc = self._world[p] if p is not None else Transform.identity()
        for n in reversed(chain):
            acc = acc.compose(self._local[n]) if n != self.root else acc
            self._world[n] = acc
        return acc

    def transform(self, a: str, b: str) -> Transform:
        """``T_a_b``, tagged ``to=a, frm=b``: maps coordinates in ``b`` to ``a``.

        Equal to ``T_lca_a⁻¹ @ T_lca_b`` for the lowest common ancestor; the
        part above the ancestor cancels, so cached root poses are used.
        """
        self._require(a)
        self._require(b)
        if a == b:
            return Transform.identity().with_frames(a, b)
        Ta = self._world_pose(a)
        Tb = self._world_pose(b)
        if a == self.root:
            out = Tb
        elif b == self.root:
            out = Ta.inverse()
        else:
            out = Ta.inverse().compose(Tb)
        return out.with_frames(a, b)

    def apply_points(self, points: Any, frm: str, to: str) -> Any:
        """Points in ``frm`` expressed in ``to``: ``T_to_frm @ p``."""
        return self.transform(to, frm).apply_points(points)

    def apply_vectors(self, vectors: Any, frm: str, to: str) -> Any:
        """Vectors (directions) in ``frm`` expressed in ``to`` (no translation)."""
        return self.transform(to, frm).apply_vectors(vectors)

    def __repr__(self) -> str:
        return f"FrameGraph(root={self.root!r}, frames={len(self)})"
