#!/usr/bin/env bash
# Set up everything Playful needs on a fresh Debian/Ubuntu machine (idempotent):
# system packages (python3-venv, graphviz, groff-base, man-db) when missing, a virtual environment in
# .venv, and the project installed into it in editable mode with its dev extras.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

PYTHON=${PYTHON:-python3}
apt_packages=()
command -v dot >/dev/null 2>&1 || apt_packages+=(graphviz)
command -v groff >/dev/null 2>&1 || apt_packages+=(groff-base)   # man pages: render and test them
command -v man >/dev/null 2>&1 || apt_packages+=(man-db)
"$PYTHON" -c 'import ensurepip, venv' >/dev/null 2>&1 || apt_packages+=(python3-venv)

if [ ${#apt_packages[@]} -gt 0 ]; then
  if [ "$(id -u)" = 0 ]; then SUDO=""; elif command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else SUDO="none"; fi
  if [ "$SUDO" = none ] || ! command -v apt-get >/dev/null 2>&1; then
    echo "setup: please install these system packages: ${apt_packages[*]}" >&2
  else
    echo "setup: installing ${apt_packages[*]}" >&2
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${apt_packages[@]}" >/dev/null
  fi
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv" >&2
  "$PYTHON" -m venv .venv
fi

stamp=.venv/.playful-installed
wanted=$(sha256sum pyproject.toml | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$wanted" ]; then
  echo "setup: installing playful and its dependencies into .venv" >&2
  .venv/bin/python -m pip install --quiet --upgrade pip "setuptools>=77"
  .venv/bin/python -m pip install --quiet -e '.[dev]'
  echo "$wanted" > "$stamp"
fi
# Byte-compile once, so cold starts stay fast even where PYTHONDONTWRITEBYTECODE is set.
.venv/bin/python -m compileall -q -j 0 playful cli stdlib >/dev/null || true
