#!/usr/bin/env bash
# The test command: set up (idempotent), lint, then the whole suite including slow checks.
# `scripts/test.sh --fast` runs everything but the tests marked slow (pytest -m "not slow").
# Other arguments go to pytest (the suite runs on every core with pytest-xdist; -n 0 runs it in
# one process). Dataset tests read FOON_DATA_DIR (default ../shared/foon-data);
# with FOON_REQUIRE_DATA=1 (as .ci/run sets) a missing dataset fails those tests instead of
# skipping them.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export FOON_DATA_DIR="${FOON_DATA_DIR:-../shared/foon-data}"
.venv/bin/ruff check .
.venv/bin/ruff format --check .
.venv/bin/lint-imports
args=()
for a in "$@"; do
  if [ "$a" = "--fast" ]; then args+=(-m "not slow"); else args+=("$a"); fi
done
# -n auto: one pytest worker per core; the browser tests share one worker (xdist_group "browser")
exec .venv/bin/python -m pytest -q -n auto --dist loadgroup "${args[@]}"
