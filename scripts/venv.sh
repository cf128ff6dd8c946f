# Sourced by scripts/app.sh and scripts/test.sh: make or reuse the virtual environment .venv in the
# checkout and install walkfit into it (editable) with the extra named by $1.
#   . scripts/venv.sh app|test
# Needs any Python >= 3.10 ($WALKFIT_PYTHON, else python3, python3.13 ... python3.10 on the PATH),
# and no sudo: the environment is the checkout's own, so a system Python that is "externally
# managed" (PEP 668: Debian, Ubuntu) is left alone. The install is skipped when pyproject.toml has
# not changed since the last one of the same extra.

walkfit_find_python() {
    local candidate
    for candidate in ${WALKFIT_PYTHON:-} python3 python3.14 python3.13 python3.12 python3.11 python3.10 python; do
        if command -v "$candidate" >/dev/null 2>&1 &&
           "$candidate" -c 'import sys; sys.exit(sys.version_info < (3, 10))' 2>/dev/null; then
            command -v "$candidate"
            return 0
        fi
    done
    return 1
}

walkfit_make_venv() {
    # $1: the Python to make it with. Tries venv with pip, then venv without pip plus a pip wheel
    # (Debian's python3-pip without python3-venv), then the system pip's --python option.
    local python="$1" wheel
    "$python" -m venv .venv >/dev/null 2>&1 && return 0
    rm -rf .venv
    "$python" -m venv --without-pip .venv >/dev/null 2>&1 || return 1
    for wheel in /usr/share/python-wheels/pip-*.whl; do
        [ -f "$wheel" ] && .venv/bin/python "$wheel/pip" install --quiet --no-index "$wheel" && return 0
    done
    "$python" -m pip --python .venv/bin/python install --quiet pip >/dev/null 2>&1 && return 0
    rm -rf .venv
    return 1
}

walkfit_venv() {
    local extra="$1" python stamp
    if [ ! -x .venv/bin/python ] ||
       ! .venv/bin/python -c 'import sys, pip; sys.exit(sys.version_info < (3, 10))' 2>/dev/null; then
        rm -rf .venv
        if ! python="$(walkfit_find_python)"; then
            echo "walkfit: no Python 3.10 or newer found (looked for \$WALKFIT_PYTHON, python3," \
                 "python3.10 ... python3.14); install one, or name it in WALKFIT_PYTHON" >&2
            return 1
        fi
        echo "walkfit: making the virtual environment .venv with $python ($("$python" --version 2>&1))"
        if ! walkfit_make_venv "$python"; then
            echo "walkfit: $python cannot make a virtual environment with pip in it; on Debian or" \
                 "Ubuntu install python3-venv (apt install python3-venv), or name another Python" \
                 "in WALKFIT_PYTHON" >&2
            return 1
        fi
    fi
    stamp=".venv/.walkfit-$extra-$(cksum < pyproject.toml | cut -d' ' -f1)"
    if [ ! -f "$stamp" ]; then
        echo "walkfit: installing walkfit[$extra] into .venv (editable)"
        .venv/bin/python -m pip install --quiet --disable-pip-version-check -e ".[$extra]" || return 1
        rm -f .venv/.walkfit-"$extra"-*
        touch "$stamp"
    fi
}
