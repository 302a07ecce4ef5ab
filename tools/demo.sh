#!/usr/bin/env bash
# The README's main command: set-up (installs what is missing, builds), then the demo transfer.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
exec .venv/bin/python tools/demo.py "$@"
