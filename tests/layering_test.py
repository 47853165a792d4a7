#!/usr/bin/env python3
"""Checks src/rct against the layers declared in src/rct/README.md: every include of another
folder goes to an earlier layer, a file over 400 lines is listed under "Long files", and the
documentation pages that comments cite exist."""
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
long_files = set(re.findall(r"^- `([a-z_/]+\.[ch]pp)`", readme, re.M))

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
for f in long_files:
    if not (root / f).exists():
        failures.append(f"Long files lists {f}, which does not exist")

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

if len(layer_of) < 8:
    failures.append(f"only {len(layer_of)} folders read from the layer list")
for f in failures:
    print(f)
print(f"layering: {len(folders)} folders, {len(failures)} problems")
sys.exit(1 if failures else 0)
