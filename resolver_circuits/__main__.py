"""``python -m resolver_circuits``."""

from resolver_circuits.cli import main

raise SystemExit(main())
