#!/usr/bin/env bash
# Set up and run every test, from nothing: for each supported Python found on this machine
# (python3, and python3.12 where it exists, which gets the newest Drake), make a virtual
# environment, install drake-vs with its test and docs extras and the example package of a law
# from outside drake-vs (examples/drake_vs_example, which the tests and docs use), lint with
# ruff and run pytest;
# installs libegl1 (for the rendered-camera tests) and chromium when missing and it can;
# then build the documentation, strict (a warning, a broken reference or a page outside the
# table of contents fails), into docs/_build/html, and check that it works offline.
set -euo pipefail
cd "$(dirname "$0")"

find_python312() {
  if python3.12 -c 'import sys' >/dev/null 2>&1; then command -v python3.12; return; fi
  if command -v pyenv >/dev/null 2>&1; then
    for candidate in "$(pyenv root)"/versions/3.12*/bin/python3.12; do
      [ -x "$candidate" ] && { echo "$candidate"; return; }
    done
  fi
}

run_tests() {  # $1: interpreter, $2: virtual environment folder
  echo "== tests on $("$1" --version 2>&1) in $2"
  [ -x "$2/bin/python" ] || "$1" -m venv "$2"
  "$2/bin/python" -m pip install --quiet --disable-pip-version-check --upgrade pip
  "$2/bin/python" -m pip install --quiet --disable-pip-version-check -e ".[test,docs]"
  "$2/bin/python" -m pip install --quiet --disable-pip-version-check -e examples/drake_vs_example
  "$2/bin/python" -m pip show drake | grep -i '^version' | sed 's/^/drake /'
  "$2/bin/ruff" check drake_vs tests experiments benchmarks examples .ci
  "$2/bin/python" -m pytest -q
}

build_docs() {  # $1: virtual environment folder
  echo "== documentation, strict, into docs/_build/html"
  local start=${SECONDS}
  "$1/bin/python" -m sphinx -W --keep-going -n -q -E -b html docs docs/_build/html
  echo "documentation built in $((SECONDS - start)) s: open docs/_build/html/index.html"
  # The site just built works offline: its formulas typeset, nothing loaded from the web.
  DRAKE_VS_BUILT_DOCS=docs/_build/html "$1/bin/python" -m pytest -q tests/docs/test_offline_site.py
}

# The replay's browser test needs Chromium (Debian's package); without it that test is skipped.
if ! command -v chromium >/dev/null 2>&1 && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
  echo "== installing chromium for the browser test"
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium; } \
    >/dev/null 2>&1 || echo "chromium could not be installed: the browser test will be skipped"
fi

if ! ldconfig -p 2>/dev/null | grep -q 'libEGL\.so\.1' && [ "$(id -u)" = 0 ] \
    && command -v apt-get >/dev/null 2>&1; then
  echo "== installing libegl1 for the rendered-camera tests (Drake's VTK renders through EGL)"
  { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libegl1; } \
    >/dev/null 2>&1 || echo "libegl1 could not be installed: the rendered-camera tests will fail"
fi

run_tests python3 .venv-test
build_docs .venv-test
python312=$(find_python312 || true)
if [ -n "${python312}" ] && [ "$(python3 -c 'import sys; print(sys.version_info[:2])')" != "(3, 12)" ]; then
  run_tests "${python312}" .venv-test-py312
else
  echo "== python3.12 not found (or python3 is 3.12): tests ran on one Python"
fi
