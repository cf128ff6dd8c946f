#!/usr/bin/env bash
# Install walkfit with the test tools into the checkout's virtual environment .venv, then run ruff
# and every test. The README's second command; .ci/run runs exactly this.
#   bash scripts/test.sh [pytest arguments]
# A ruff finding fails the run, but the tests run all the same, so that one run reports both.
set -uo pipefail
cd "$(dirname "$0")/.."
. scripts/venv.sh
walkfit_venv test || exit 1

# The browser tests drive Debian's Chromium through Playwright (Playwright's own browser download
# is not used). Install it when it is missing and we may (root on a Debian-like system).
if [ ! -x /usr/bin/chromium ] && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    log="${TMPDIR:-/tmp}/walkfit-apt.log"
    echo "scripts/test.sh: installing Debian's chromium for the browser tests (log: $log)"
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) \
        >"$log" 2>&1 || echo "scripts/test.sh: could not install chromium (see $log)"
fi

.venv/bin/python -m ruff check .
lint=$?
[ "$lint" = 0 ] || echo "scripts/test.sh: ruff check . found problems (above)" >&2

.venv/bin/python -m pytest "$@"
rc=$?
if [ "$rc" = 5 ]; then
    echo "scripts/test.sh: pytest collected no tests; that is a failure" >&2
    rc=1
fi
[ "$rc" = 0 ] || exit "$rc"
exit "$lint"
