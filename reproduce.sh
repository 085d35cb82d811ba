#!/usr/bin/env bash
# The main job, from nothing: make .venv, install drake-vs, run the showcase (both laws on
# every benchmark task) and render the diagrams into diagrams/.
set -euo pipefail
cd "$(dirname "$0")"
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e .
.venv/bin/drake-vs showcase --out diagrams
