"""``python -m xyzw``: the ``xyzw`` command."""

from xyzw.apps.cli import main

raise SystemExit(main())
