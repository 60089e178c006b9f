#!/usr/bin/env bash
# Regenerates README.md's performance section: runs the bench sweeps on the
# default adapter (lavapipe here) into docs/bench/, then copies
# docs/bench/summary.md between the README's bench markers.
#   scripts/bench-readme.sh            (from the repository root)
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp/xdg}"
mkdir -p "$XDG_RUNTIME_DIR"
# UBERSHADE_BIN=path skips the release build (GPU time is lavapipe's either way).
if [ -z "${UBERSHADE_BIN:-}" ]; then
    cargo build --release -p ubershade
fi
bin="${UBERSHADE_BIN:-target/release/ubershade}"
out=docs/bench
# The IBL sweep's own directory (docs/bench/ibl) is kept.
mkdir -p "$out"
rm -f "$out"/bench.json "$out"/summary.md "$out"/*.png
# 5 timed frames a configuration: the naive and forward frames at 1024
# lights take 20-30 s each on this project's 2-core machine.
frames=5
# many-lights: every light count up to 1024 × culling × precision (octahedral).
"$bin" bench --floor --frames "$frames" --out "$out" --scenes many-lights \
    --lights 1,16,64,256,1024 --culling forward,naive,tiled,tiled-2.5d,auto \
    --precision f32,f16,compact --encoding octahedral
# 4096 lights: the culled strategies only (naive and forward take over a minute a frame).
"$bin" bench --append --frames "$frames" --out "$out" --scenes many-lights --lights 4096 \
    --culling tiled,tiled-2.5d,auto --precision f32 --encoding octahedral
# Overdraw: deferred against forward at depth complexity 6.
"$bin" bench --append --frames "$frames" --out "$out" --scenes stacked-panels --lights 256 \
    --culling forward,naive,tiled --precision f32,compact --encoding octahedral
python3 - "$out/summary.md" <<'PY'
import re, sys
summary = open(sys.argv[1]).read().strip()
readme = open("README.md").read()
start, end = "<!-- bench:begin -->", "<!-- bench:end -->"
new = re.sub(re.escape(start) + ".*?" + re.escape(end),
             lambda _: f"{start}\n{summary}\n{end}", readme, flags=re.S)
open("README.md", "w").write(new)
PY
echo "README.md updated from $out/summary.md"
