#!/usr/bin/env bash
# Set up (see setup.sh) and run the main demo: check and compile the paper's Algorithm 2.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
mkdir -p out
echo "\$ playc check -I nao examples/algorithm2.play"
.venv/bin/playc check -I nao examples/algorithm2.play
echo "\$ playc compile -I nao examples/algorithm2.play -o out/algorithm2.json"
.venv/bin/playc compile -I nao examples/algorithm2.play -o out/algorithm2.json
.venv/bin/python - <<'PY'
import json
ir = json.load(open("out/algorithm2.json"))
defs = {d["name"]: d for d in ir["definitions"]}

def show(statements, depth=0, seen=()):
    for s in statements:
        target = f"targeting {s['targeting']}: " if s["targeting"] else ""
        print("  " * depth + "- " + target + s["node"])
        if s["node"] in defs and s["node"] not in seen:
            show(defs[s["node"]]["statements"], depth + 1, seen + (s["node"],))

print(f"out/algorithm2.json: Playful IR version {ir['playful_ir']}, "
      f"{len(ir['definitions'])} definitions; the tree:")
show(ir["root"]["statements"])
PY
