#!/usr/bin/env bash
# Install what the tests need and run them. The README's test command; .ci/run calls it.
#   bash scripts/test.sh [pytest arguments]
set -uo pipefail
cd "$(dirname "$0")/.."

python3 -m pip install --quiet --disable-pip-version-check -r requirements-test.txt || exit 1

# The browser tests drive Debian's Chromium through Playwright (Playwright's own browser download
# is not used). Install it when it is missing and we may.
if [ ! -x /usr/bin/chromium ] && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) \
        >/tmp/walkfit-apt.log 2>&1 || echo "scripts/test.sh: could not install chromium (see /tmp/walkfit-apt.log)"
fi

python3 -m pytest "$@"
rc=$?
if [ "$rc" = 5 ]; then
    echo "scripts/test.sh: pytest collected no tests; that is a failure" >&2
    exit 1
fi
exit "$rc"
