#!/usr/bin/env bash
# Set up (see setup.sh) and run the whole test suite, on every core (pytest-xdist; tests marked
# with an xdist_group run one after another on one worker). Arguments go to pytest (-n 0: one process).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
exec .venv/bin/python -m pytest -q -n auto --dist loadgroup "$@"
