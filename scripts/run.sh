#!/usr/bin/env bash
# Installs the dependencies, builds AMB Studio and runs the main job on the embedded default problem.
# Until the simulator and pipeline exist, the main job is the reference's appendix C benchmark: the stable
# gain range, margins and Tustin transform of (C.1), plus a Bode figure of the plant.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release
cmake --build build/release -j2
mkdir -p out
./build/release/app/ambstudio-cli mu --benchmark appendix-c --out out/appendix_c.json
./build/release/app/ambstudio-cli figure bode --from resources/examples/appendix_c_plant.json --out out/appendix_c_bode.png
./build/release/app/ambstudio-cli simulate --system sensed --duration 1 --rate 10000 \
  --excitation "sweep:amplitude=50e-6,f0=5,f1=300" --out out/sensed_sweep.csv
echo "results in out/appendix_c.json, out/appendix_c_bode.png and out/sensed_sweep.csv" >&2
