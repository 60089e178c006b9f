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
rm -rf "$out"
# many-lights: every light count up to 1024 × culling × precision (octahedral).
"$bin" bench --floor --out "$out" --scenes many-lights --lights 1,16,64,256,1024 \
    --culling forward,naive,tiled,auto --precision f32,f16,compact --encoding octahedral
# 4096 lights: the culled strategies only (naive and forward take 16–25 s a frame here).
"$bin" bench --append --out "$out" --scenes many-lights --lights 4096 \
    --culling tiled,auto --precision f32 --encoding octahedral
# Overdraw: deferred against forward at depth complexity 6.
"$bin" bench --append --out "$out" --scenes stacked-panels --lights 256 \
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
