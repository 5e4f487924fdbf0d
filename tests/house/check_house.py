#!/usr/bin/env python3
"""The house rules that a reader of the tree relies on, checked over the files git tracks:

  1. no source file under components/ is longer than MAX_LINES lines;
  2. nothing under components/ includes from tests/ (an #include or a CMake include directory);
  3. the neutral transport API (transport.hpp) names no DDS vendor;
  4. no file refers to a numbered work session or an issue number, which a reader cannot look up.

Usage: check_house.py REPO_ROOT. Prints every violation as FILE:LINE: WHAT and exits 1 if any."""
import pathlib
import re
import subprocess
import sys

MAX_LINES = 600
SOURCE_SUFFIXES = {".cpp", ".hpp", ".h", ".c", ".mjs", ".py"}
VENDOR_WORDS = re.compile(r"fast\s*dds|fastrtps|cyclone|eprosima|\bdds_", re.IGNORECASE)
HISTORY = re.compile(r"\b(sessions?|issues?)\s+#?\d+\b|\bissue\s+#\d+|\bround\s+\d+\b", re.IGNORECASE)
# An #include of a test header, or the test-support include directory (tests/support).
TESTS_INCLUDE = re.compile(r'#\s*include\s*[<"][^>"]*\btests/|\btests/support\b')


def tracked(root: pathlib.Path) -> list[pathlib.Path]:
    out = subprocess.run(["git", "-C", str(root), "ls-files", "--cached", "--others", "--exclude-standard"],
                         check=True, capture_output=True, text=True).stdout.split("\n")
    return [root / p for p in out if p and "node_modules/" not in p and (root / p).is_file()]


def main() -> int:
    root = pathlib.Path(sys.argv[1]).resolve()
    problems: list[str] = []
    for path in tracked(root):
        rel = path.relative_to(root).as_posix()
        if path.suffix in {".svg", ".mcap", ".png", ".json"} and not rel.startswith("idl/"):
            continue
        try:
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError:
            continue
        lines = text.split("\n")
        under_components = rel.startswith("components/")
        if under_components and path.suffix in SOURCE_SUFFIXES and len(lines) > MAX_LINES:
            problems.append(f"{rel}:1: {len(lines)} lines (over {MAX_LINES}): split it by what its parts are")
        for n, line in enumerate(lines, 1):
            if under_components and TESTS_INCLUDE.search(line):
                problems.append(f"{rel}:{n}: includes from tests/: {line.strip()}")
            if rel != "tests/house/check_house.py" and HISTORY.search(line):
                problems.append(f"{rel}:{n}: refers to a numbered session or issue: {line.strip()[:120]}")
        if rel == "components/runtime/transport/include/tandem/transport/transport.hpp":
            for n, line in enumerate(lines, 1):
                if VENDOR_WORDS.search(line):
                    problems.append(f"{rel}:{n}: the neutral transport API names a vendor: {line.strip()}")
    for p in problems:
        print(p)
    print(f"house rules: {len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
