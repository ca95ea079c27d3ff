"""Run only the rosidl generators the build compiles (run with the ROS 2 env's python).

`rosidl generate` without `-t`/`-ts` runs every generator, C++ ones included, and with them
it exits 1 (the wheels register each generator twice and the strict mode refuses the
duplicates). Here the same extensions are loaded leniently by name and each is run once:
the C and Python type representations, and the C, Fast DDS C and introspection C type
supports, into OUTPUT/<extension name> as `rosidl generate` lays them out.

Usage: python rosidl_generate.py OUTPUT INCLUDE_DIR PACKAGE FILE...
"""

from __future__ import annotations

import inspect
import sys
import warnings
from pathlib import Path
from typing import Any

TYPES = ("c", "py")
TYPESUPPORTS = ("c", "fastrtps_c", "introspection_c")


def main(argv: list[str]) -> int:
    from rosidl_cli.command.generate.extensions import (
        load_type_extensions,
        load_typesupport_extensions,
    )

    output, include, package, *files = argv
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        found = [
            *load_type_extensions(specs=list(TYPES), strict=False),
            *load_typesupport_extensions(specs=list(TYPESUPPORTS), strict=False),
        ]
    extensions: dict[tuple[str, str], Any] = {}
    for ext in found:  # each is registered twice: keep one per (class, name)
        extensions.setdefault((type(ext).__qualname__, ext.name), ext)
    if len(extensions) != len(TYPES) + len(TYPESUPPORTS):
        names = sorted(name for _, name in extensions)
        print(f"rosidl generators missing: found {names}", file=sys.stderr)
        return 1
    for ext in extensions.values():
        kwargs: dict[str, Any] = {}
        if "type_description_files" in inspect.signature(ext.generate).parameters:
            kwargs["type_description_files"] = None
        ext.generate(package, files, [include], output_path=Path(output) / ext.name, **kwargs)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
