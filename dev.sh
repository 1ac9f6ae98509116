#!/bin/sh
# gaitstats set-up and everyday commands; see README.md.
#   ./dev.sh run     create .venv from environment.lock (once) and run the whole pipeline
#   ./dev.sh test    create .venv from environment.lock (once) and run the whole test suite (as CI)
#   ./dev.sh test-fast   the suite without the workflow and SLURM tests (~1 min), for development
#   ./dev.sh lock    regenerate environment.lock from pyproject.toml (needs PyPI)
#   ./dev.sh env     only create / update .venv
set -eu
cd "$(dirname "$0")"
PYTHON=${PYTHON:-python3}
VENV=${VENV:-.venv}
STAMP="$VENV/.gaitstats-installed"

env_ok() {
    [ -f "$STAMP" ] && [ "$STAMP" -nt environment.lock ] && [ "$STAMP" -nt pyproject.toml ]
}

make_env() {
    if env_ok; then return 0; fi
    "$PYTHON" -c 'import sys; sys.exit(not ((3, 11) <= sys.version_info[:2] < (3, 13)))' || {
        echo "gaitstats needs Python 3.11 or 3.12 (environment.lock was made with 3.11); found $("$PYTHON" --version)." >&2
        echo "Set PYTHON=/path/to/python3.11 and try again." >&2
        exit 1
    }
    [ -x "$VENV/bin/python" ] || "$PYTHON" -m venv "$VENV"
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --require-hashes -r environment.lock
    "$VENV/bin/python" -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation -e .
    touch "$STAMP"
}

cmd=${1:-help}
[ $# -gt 0 ] && shift
case "$cmd" in
    env)
        make_env ;;
    run)
        make_env
        exec "$VENV/bin/snakemake" --cores 2 "$@" ;;
    test)
        make_env
        exec "$VENV/bin/python" -m pytest "$@" ;;
    test-fast)
        make_env
        exec "$VENV/bin/python" -m pytest -m "not slow and not slurm" "$@" ;;
    lock)
        [ -x "$VENV/bin/pip-compile" ] || { make_env; "$VENV/bin/python" -m pip install --quiet pip-tools; }
        exec "$VENV/bin/pip-compile" --quiet --generate-hashes --allow-unsafe --extra test --extra slurm --extra spm --strip-extras \
            --output-file environment.lock pyproject.toml ;;
    *)
        sed -n '2,7p' "$0" | sed 's/^# \{0,1\}//'
        [ "$cmd" = help ] ;;
esac
