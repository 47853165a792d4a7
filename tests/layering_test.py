#!/usr/bin/env python3
"""Checks src/rct against the layers declared in src/rct/README.md: every include of another
folder goes to an earlier layer, a file over 400 lines is listed under "Long files", a function
over 80 lines under "Long functions", and the documentation pages that comments cite exist; and
that tests/ mirrors src/rct/ (docs/testing.md, "Where each suite lives")."""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1]) / "src" / "rct"
readme = (root / "README.md").read_text()

layer_of = {}
section = ""
for line in readme.splitlines():
    if line.startswith("## "):
        section = line[3:]
    m = re.match(r"(\d+)\. (.*)", line)
    if section.startswith("Layers") and m:
        for name in re.findall(r"`([a-z_]+)`", m.group(2).split("—")[0]):
            layer_of[name] = int(m.group(1))
long_files = set(re.findall(r"^- `([a-z_/0-9]+\.[ch]pp)` —", readme, re.M))
long_functions = set(re.findall(r"^- `([a-z_/0-9]+\.[ch]pp)` `([A-Za-z_:~0-9]+)` —", readme, re.M))
MAX_FUNCTION_LINES = 80
NOT_A_FUNCTION = ("namespace", "}", "#", "//", "struct", "class", "enum", "using", "template",
                  "extern", "static_assert", "inline constexpr", "constexpr")


def functions(text):
    """(name, first line, lines) of every definition at column 0 (the tree's style: namespace
    contents are not indented), from its signature to its closing brace at column 0."""
    lines = text.split("\n")
    i = 0
    while i < len(lines):
        line = lines[i]
        if line and not line[0].isspace() and "(" in line and not line.startswith(NOT_A_FUNCTION):
            k = i
            while k < len(lines) and not lines[k].rstrip().endswith(("{", ";")):
                k += 1
            if k < len(lines) and lines[k].rstrip().endswith("{") and "=" not in line.split("(")[0]:
                j = k + 1
                while j < len(lines) and not lines[j].startswith("}"):
                    j += 1
                m = re.search(r"([\w:~]+)\s*\(", line)
                yield (m.group(1) if m else line), i + 1, j - i + 1
                i = j
            else:
                i = k
        i += 1


failures = []
folders = sorted(p.name for p in root.iterdir() if p.is_dir())
for f in folders:
    if f not in layer_of:
        failures.append(f"src/rct/{f}/ is in no layer of src/rct/README.md")
for path in sorted(root.rglob("*.[ch]pp")):
    rel = path.relative_to(root)
    text = path.read_text()
    if len(rel.parts) > 1:
        here = rel.parts[0]
        for inc in re.findall(r'^#include "rct/([a-z_]+)/', text, re.M):
            if inc == here or here not in layer_of:
                continue
            if inc not in layer_of:
                failures.append(f"{rel}: includes rct/{inc}/, which is in no layer")
            elif layer_of[inc] >= layer_of[here]:
                failures.append(
                    f"{rel}: includes rct/{inc}/ (layer {layer_of[inc]}) from layer {layer_of[here]}")
    lines = text.count("\n")
    if lines > 400 and str(rel) not in long_files:
        failures.append(f"{rel}: {lines} lines, over 400 and not listed under Long files")
    for name, first, n in functions(text):
        if n <= MAX_FUNCTION_LINES:
            continue
        if (str(rel), name) in long_functions:
            long_functions.discard((str(rel), name))  # listed and still long: its entry is used
        else:
            failures.append(f"{rel}:{first}: {name} is {n} lines, over {MAX_FUNCTION_LINES} and "
                            "not listed under Long functions")
for f in long_files:
    if not (root / f).exists():
        failures.append(f"Long files lists {f}, which does not exist")
for f, name in sorted(long_functions):
    failures.append(f"Long functions lists {f} {name}, which is no longer over "
                    f"{MAX_FUNCTION_LINES} lines (or does not exist): take it off the list")

# Comments cite documentation pages that exist (docs/*.md), not README sections.
repo = root.parent.parent
cited = list(root.rglob("*.[ch]pp")) + list((repo / "tests").rglob("*.[ch]pp"))
cited += list((repo / "experiments").glob("*.toml")) + list((repo / "plots").glob("*.py"))
for path in sorted(cited):
    text = path.read_text()
    for page in re.findall(r"docs/([a-z_]+\.md)", text):
        if not (repo / "docs" / page).exists():
            failures.append(f"{path.relative_to(repo)}: cites docs/{page}, which does not exist")
    if re.search(r'README, "', text):
        failures.append(f"{path.relative_to(repo)}: cites a README section; cite a docs/ page")

# tests/ mirrors src/rct/: a suite in tests/<folder>/ is named after a file of src/rct/<folder>/,
# or is one of the suites docs/testing.md names with the reason it spans a folder.
tests = repo / "tests"
guide = (repo / "docs" / "testing.md").read_text()
spanning = set(re.findall(r"`tests/([a-z_]+/[a-z_0-9]+_test\.cpp)`", guide))
for path in sorted(tests.rglob("*_test.cpp")):
    rel = path.relative_to(tests)
    if rel.parts[0] in ("allocation", "fuzz"):
        continue
    if len(rel.parts) != 2:
        failures.append(f"tests/{rel}: a suite lives in tests/<folder>/ as src/rct/<folder>/")
        continue
    folder, stem = rel.parts[0], rel.name[: -len("_test.cpp")]
    if not (root / folder).is_dir():
        failures.append(f"tests/{rel}: there is no src/rct/{folder}/")
    elif not list((root / folder).rglob(stem + ".[ch]pp")) and str(rel) not in spanning:
        failures.append(f"tests/{rel}: no src/rct/{folder}/{stem}.cpp or .hpp, and docs/testing.md "
                        "does not name it among the suites that span a folder")
for rel in sorted(spanning):
    if not (tests / rel).exists():
        failures.append(f"docs/testing.md names tests/{rel}, which does not exist")

if len(layer_of) < 8:
    failures.append(f"only {len(layer_of)} folders read from the layer list")
for f in failures:
    print(f)
print(f"layering: {len(folders)} folders, {len(failures)} problems")
sys.exit(1 if failures else 0)
