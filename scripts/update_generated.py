"""Regenerate the generated files that are committed: netlists/ (and docs images).

Run with ``make generated``; ``tests/test_generated.py`` fails when they are stale.
"""

from __future__ import annotations

from pathlib import Path

from resolver_circuits.build import shipped_netlists
from resolver_circuits.files import write_files
from resolver_circuits.schematic.outputs import write_doc_images

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    for path in write_files(ROOT / "netlists", shipped_netlists()):
        print(path.relative_to(ROOT))
    for path in write_doc_images(ROOT / "docs" / "images"):
        print(path.relative_to(ROOT))


if __name__ == "__main__":
    main()
