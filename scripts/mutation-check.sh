#!/usr/bin/env bash
# Mutation check (not in CI: it rebuilds once per mutant): applies each mutant of a list (default
# tests/mutants.tsv), builds, runs the tests it names and prints KILLED / SURVIVED / NOT APPLICABLE
# per mutant and a total; exit 0 only when every mutant is killed. Works on a copy of the tree in
# build-mutants/, never on the tree itself.
#   scripts/mutation-check.sh [--list] [--only NAME]... [--ref COMMIT] [FILE]
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${1:-}" != "--list" ] && [ "${1:-}" != "-h" ] && [ "${1:-}" != "--help" ]; then
  bash scripts/install-deps.sh
fi
command -v python3 > /dev/null || { apt-get update -q && apt-get install -y -q python3; }
exec python3 scripts/mutation_check.py "$@"
