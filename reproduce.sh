#!/usr/bin/env bash
# The main job, from nothing: make .venv, install drake-vs, reproduce the paper's figures
# and the report into results/ (every law on every benchmark task), and render diagrams/.
set -euo pipefail
cd "$(dirname "$0")"
[ -x .venv/bin/python ] || python3 -m venv .venv
.venv/bin/python -m pip install --quiet --disable-pip-version-check --upgrade pip
.venv/bin/python -m pip install --quiet --disable-pip-version-check -e .
.venv/bin/drake-vs reproduce --out results
.venv/bin/drake-vs diagrams --out diagrams
