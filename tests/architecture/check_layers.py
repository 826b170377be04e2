#!/usr/bin/env python3
"""The architecture rules of docs/architecture.md, checked on the source tree:
- includes point down the layer order (a folder includes only its own and lower layers);
- no source file over 600 lines;
- no function body over 80 lines, outside data tables (a function whose comment line just
  above says "(data table)" is one: e.g. the case-file key table).
Usage: check_layers.py SOURCE_DIR [--list]. Exits 1 naming each violation."""
import pathlib
import re
import sys

# Lowest first. Folders on one line are one layer (they may include each other).
LAYERS = [
    ["util"],
    ["geometry"],
    ["pairs", "linalg"],
    ["hydrodynamics", "contacts"],
    ["forces"],
    ["stress"],
    ["state"],
    ["problem"],
    ["integrators"],
    ["io"],
    ["run"],
    ["sweep"],
    ["study"],
    ["cli"],
]
RANK = {folder: rank for rank, folders in enumerate(LAYERS) for folder in folders}
MAX_FILE_LINES = 600
MAX_FUNCTION_LINES = 80
INCLUDE = re.compile(r'^\s*#\s*include\s+"oobleck/([a-z_]+)/')
# A function definition starts at column 0 (or inside a namespace, no indent) and ends with
# "{" on the same line; data tables ("= {", "[] = {") are not functions.
FUNCTION_START = re.compile(r"^[A-Za-z_~][^;=]*\)\s*(const)?\s*(noexcept)?\s*(override)?\s*(->\s*[^{]+)?\{\s*$")


def folder_of(path, root):
    parts = path.relative_to(root).parts
    if parts[0] == "include":
        return parts[2] if len(parts) > 3 else None
    if parts[0] == "src":
        return parts[1] if len(parts) > 2 else None
    return None


def check_includes(path, root):
    folder = folder_of(path, root)
    if folder not in RANK:
        return [f"{path.relative_to(root)}: folder '{folder}' is not in the layer table"] if folder else []
    out = []
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
        m = INCLUDE.match(line)
        if m and RANK.get(m.group(1), -1) > RANK[folder]:
            out.append(f"{path.relative_to(root)}:{number}: {folder} includes {m.group(1)} (a higher layer)")
    return out


def function_starts(lines):
    """(first line, line with the opening brace) of each function definition: a signature
    that starts at column 0 and may continue over indented lines until its "{"."""
    k = 0
    while k < len(lines):
        line = lines[k]
        table = k > 0 and "(data table)" in lines[k - 1]
        if FUNCTION_START.match(line) and not table:
            yield k, k
        elif re.match(r"^[A-Za-z_~][^;{}]*\(", line) and not line.rstrip().endswith(";") and not table:
            j = k + 1  # a signature over several lines: find its "{" before any ";"
            while j < len(lines) and j < k + 8 and lines[j].startswith(" ") and ";" not in lines[j]:
                if lines[j].rstrip().endswith("{"):
                    yield k, j
                    break
                j += 1
        k += 1


def long_functions(path, root):
    lines = path.read_text(encoding="utf-8").splitlines()
    out = []
    for start, brace in function_starts(lines):
        depth, k = 0, brace
        while k < len(lines):
            depth += lines[k].count("{") - lines[k].count("}")
            if depth <= 0:
                break
            k += 1
        length = k - start + 1
        if length > MAX_FUNCTION_LINES:
            out.append(f"{path.relative_to(root)}:{start + 1}: function of {length} lines (limit {MAX_FUNCTION_LINES})")
    return out


def main():
    root = pathlib.Path(sys.argv[1]).resolve()
    sources = sorted(p for d in ("src", "include", "tests", "bench") for p in (root / d).rglob("*") if p.suffix in (".cpp", ".hpp"))
    problems = []
    for path in sources:
        if path.parts[len(root.parts)] in ("src", "include"):
            problems += check_includes(path, root)
        count = len(path.read_text(encoding="utf-8").splitlines())
        if count > MAX_FILE_LINES:
            problems.append(f"{path.relative_to(root)}: {count} lines (limit {MAX_FILE_LINES})")
        problems += long_functions(path, root)
    for p in problems:
        print(p)
    print(f"check_layers: {len(sources)} files, {len(problems)} violations")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
