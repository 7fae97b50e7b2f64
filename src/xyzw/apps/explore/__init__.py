"""The interactive explorer: ``xyzw explore`` serves it as a local web page, ``xw.explore()`` shows it in
Jupyter. Both draw what :mod:`xyzw.apps.explore.model` and :mod:`xyzw.apps.explore.spaces` compute."""

from xyzw.apps.explore.notebook import explore

__all__ = ["explore"]
