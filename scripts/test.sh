#!/usr/bin/env bash
# Install walkfit with what the tests need and run them. The README's test command; .ci/run calls it.
#   bash scripts/test.sh [pytest arguments]
# Without ../shared/mocap/cmu beside the repository, the tests that need real CMU clips download
# the sample clips once into walkfit's cache (or skip, saying why, when offline).
set -uo pipefail
cd "$(dirname "$0")/.."

# walkfit itself (editable: the checkout is what runs) with the app, the experiments and the
# test tools (pyproject.toml's "test" extra).
python3 -m pip install --quiet --disable-pip-version-check -e ".[test]" || exit 1

# The browser tests drive Debian's Chromium through Playwright (Playwright's own browser download
# is not used). Install it when it is missing and we may.
if [ ! -x /usr/bin/chromium ] && command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    log="${TMPDIR:-/tmp}/walkfit-apt.log"
    (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium) \
        >"$log" 2>&1 || echo "scripts/test.sh: could not install chromium (see $log)"
fi

python3 -m pytest "$@"
rc=$?
if [ "$rc" = 5 ]; then
    echo "scripts/test.sh: pytest collected no tests; that is a failure" >&2
    exit 1
fi
exit "$rc"
