#!/usr/bin/env bash
# The whole set-up on a fresh Debian or Ubuntu machine: the system packages that are
# missing, then this project in a virtual environment, .venv, beside this folder.
#
#   scripts/setup.sh          to run scenarios: python3-venv where `python3 -m venv` lacks it
#   scripts/setup.sh --dev    to run the tests as well, which also need:
#                               bubblewrap             the sandbox (orchestration/sandbox.py)
#                               gcc                    the native and test FMUs
#                               valgrind               memcheck over C hosts (tests/test_shell_errors.py)
#                               gcc-mingw-w64-x86-64   the Windows DLLs of the native FMUs
#                               wine64, wine           to run those DLLs
#                               util-linux             unshare, setpriv (tests confine what they signal)
# It says what it installs, and installs nothing that is there already (apt-get, with sudo
# when not root). Then: .venv (made if missing), pip install -e . (or '.[dev]').
set -euo pipefail
cd "$(dirname "$0")/.."

dev=0
[ "${1:-}" = "--dev" ] && dev=1

need=()
python3 -m venv --help >/dev/null 2>&1 && python3 -c "import ensurepip" 2>/dev/null || need+=(python3-venv)
if [ $dev = 1 ]; then
    command -v bwrap >/dev/null || need+=(bubblewrap)
    command -v gcc >/dev/null || need+=(gcc)
    command -v valgrind >/dev/null || need+=(valgrind)
    command -v x86_64-w64-mingw32-gcc >/dev/null || need+=(gcc-mingw-w64-x86-64)
    command -v wine >/dev/null || need+=(wine64 wine)
    { command -v unshare && command -v setpriv; } >/dev/null || need+=(util-linux)
fi
if [ ${#need[@]} -gt 0 ]; then
    echo "scripts/setup.sh: installing the Debian packages ${need[*]}" >&2
    sudo=""
    [ "$(id -u)" = 0 ] || sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${need[@]}" >/dev/null
fi

[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/pip install --quiet --upgrade pip
if [ $dev = 1 ]; then
    .venv/bin/pip install --quiet -e '.[dev]'
else
    .venv/bin/pip install --quiet -e .
fi
echo "scripts/setup.sh: ready (.venv)" >&2
