#!/bin/sh
# Regenerates the numbers in outputs/benchmarks/uvlm.md: flexrom's criterion bench, then PteraSoftware on the same
# grids and wakes (needs `pip install pterasoftware`; PYTHON may point at a virtual environment's interpreter).
set -e
cd "$(dirname "$0")/../.."
PYTHON=${PYTHON:-python3}
cargo bench --bench uvlm 2>&1 | grep -E "^uvlm_step/|time:"
$PYTHON tests/benches/ptera_uvlm.py 5 50 20
$PYTHON tests/benches/ptera_uvlm.py 10 100 10
$PYTHON tests/benches/ptera_uvlm.py 10 100 50
