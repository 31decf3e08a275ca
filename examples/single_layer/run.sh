#!/usr/bin/env bash
# The study's single-layer impact (section 4.3, Fig. 14) in one command: weave the layer (or take
# it from the layer library), run the bullet into it, and print the summary beside the study's.
#
#   bash examples/single_layer/run.sh [--fsk 0.1] [--out out/single_layer_fsk0.1] [--threads 2]
#                                     [--endtim 6e-5] [--vz -300] [--library out/layers.db] [--small]
#                                     [--recipe FILE] [--master FILE]
#
# Writes into --out: layer.k + layer.json (the woven layer and its yarn names), deck.k (the
# parameters, then *INCLUDE of the layer and of single_layer.k), run/ (weft run --out: glstat,
# matsum, rcforc, erosion.csv, d3plot), run/projectile.csv, run/summary.json, weft.log.
# --small: the fast stand-in of the default test suite (small/), not the study's model.
# --recipe / --master: another layer recipe / master deck in place of the example's (the
# candidate studies of the README; give each its own --library or a recipe with its own name).
# The deck is single_layer.k for both, with the layer and the bullet mesh included before it.
# Environment: WEFT_BIN (default build/bin), run from the repository root or anywhere.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${WEFT_BIN:-$root/build/bin}"
fsk=0.1
out=""
threads=2
endtim=""
vz=""
library="$root/out/layers.db"
small=0
recipe_opt=""
master_opt=""
while [ $# -gt 0 ]; do
  case "$1" in
    --fsk) fsk="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --endtim) endtim="$2"; shift 2 ;;
    --vz) vz="$2"; shift 2 ;;
    --library) library="$2"; shift 2 ;;
    --small) small=1; shift ;;
    --recipe) recipe_opt="$2"; shift 2 ;;
    --master) master_opt="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "run.sh: unknown argument '$1' (--help lists them)" >&2; exit 2 ;;
  esac
done
if [ "$small" = 1 ]; then
  recipe="$here/small/layer_q6_small.toml"; bullet="$here/small/bullet_mesh_small.k"
  name="ct709_single_q6_small"; [ -n "$out" ] || out="$root/out/single_layer_small_fsk$fsk"
else
  recipe="$here/layer_q10_1m.toml"; bullet="$here/bullet_mesh.k"
  name="ct709_single_q10_1m"; [ -n "$out" ] || out="$root/out/single_layer_fsk$fsk"
fi
master="$here/single_layer.k"
if [ -n "$recipe_opt" ]; then
  recipe="$(cd "$(dirname "$recipe_opt")" && pwd)/$(basename "$recipe_opt")"
  name="$(sed -n 's/^ *name *= *"\([^"]*\)".*/\1/p' "$recipe" | head -1)"
  [ -n "$name" ] || { echo "run.sh: $recipe_opt has no [layer] name" >&2; exit 2; }
fi
if [ -n "$master_opt" ]; then
  master="$(cd "$(dirname "$master_opt")" && pwd)/$(basename "$master_opt")"
fi
for t in weft weft-layers weft-post; do
  [ -x "$bin/$t" ] || { echo "run.sh: $bin/$t not found (bash tools/setup.sh builds it; WEFT_BIN=... elsewhere)" >&2; exit 2; }
done
mkdir -p "$out" "$(dirname "$library")"
out="$(cd "$out" && pwd)"

# The layer: woven once and kept in the library (weave_once.sh says when it is woven again).
. "$here/weave_once.sh"
weave_once run.sh "$bin" "$library" "$recipe" "$name"
"$bin/weft-layers" --db "$library" export "$name" --out "$out/layer.k"
"$bin/weft-layers" --db "$library" --json show "$name" > "$out/layer.json"

{
  echo "*KEYWORD"
  echo "\$ made by examples/single_layer/run.sh: parameters first (they win), the layer, the master deck"
  echo "*PARAMETER"
  printf 'R fsk     %10s\n' "$fsk"
  [ -n "$endtim" ] && printf 'R endtim  %10s\n' "$endtim"
  [ -n "$vz" ] && printf 'R vz      %10s\n' "$vz"
  echo "*INCLUDE"
  echo "layer.k"
  echo "*INCLUDE"
  echo "$bullet"
  echo "*INCLUDE"
  echo "$master"
  echo "*END"
} > "$out/deck.k"

rm -rf "$out/run"
t0=$(date +%s%N)
set +e
"$bin/weft" run "$out/deck.k" --out "$out/run" --threads "$threads" 2>&1 | tee "$out/weft.log"
rc=${PIPESTATUS[0]}
set -e
t1=$(date +%s%N)
ms=$(( (t1 - t0) / 1000000 ))
wall="$((ms / 1000)).$(printf %03d $((ms % 1000)))"
echo "run.sh: weft run exit $rc, ${wall} s wall on $threads thread(s)" | tee -a "$out/weft.log"
[ "$rc" = 0 ] || { echo "run.sh: weft run did not terminate normally; no summary" >&2; exit "$rc"; }
"$bin/weft-post" single-layer "$out/run" --layer "$out/layer.json" --bullet-part 10 \
  --bullet-contact 10 --fsk "$fsk" --study "$here/study.json"
echo "run.sh: summary in $out/run/summary.json, bullet history in $out/run/projectile.csv"
