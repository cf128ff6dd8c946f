#!/usr/bin/env bash
# Install walkfit with the app into the checkout's virtual environment .venv and start the app.
# The README's first command.
#   bash scripts/app.sh [streamlit arguments, e.g. --server.port 8502]
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/venv.sh
walkfit_venv app
exec .venv/bin/python -m streamlit run app.py --browser.gatherUsageStats false "$@"
