#!/usr/bin/env bash
# Prepares the layer of the fabric campaign (campaign.toml): weaves the small stand-in's layer
# (examples/single_layer/small/layer_q6_small.toml) into the layer library once, exactly as
# examples/single_layer/run.sh --small does, exports it, and writes the campaign's copy of it with
# the effect catalogue's layer constants as *PARAMETER names.
#
#   bash examples/single_layer_gap/prepare.sh [--library out/layers.db]
#
# Writes out/single_layer_gap/: layer.k (the export, as run.sh writes it), layer.json (weft-layers
# show --json: yarn names and parts for the extractors), layer_param.k (layer.k with
#   yarn MAT_003 (mid 1)     SIGY -> &ysigy, SRC -> &ysrc, SRP -> &ysrp
#   membrane MAT_002 (mid 3) EA, EB -> &mem_e, GAB -> &mem_g
#   yarn-yarn single surface FS, FD -> &fss, SFSA, SFSB -> &yysfs
# ). Each replaced field must hold the recipe's value (3.6e9, 0, 0, 2.7e10, 1.134e8, 0.2, 0.1):
# a changed recipe or export format stops this script instead of giving the campaign a layer
# whose "off" values are not the woven layer's. Environment: WEFT_BIN (default build/bin).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
bin="${WEFT_BIN:-$root/build/bin}"
library="$root/out/layers.db"
while [ $# -gt 0 ]; do
  case "$1" in
    --library) library="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "prepare.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
recipe="$root/examples/single_layer/small/layer_q6_small.toml"
name="ct709_single_q6_small"
out="$root/out/single_layer_gap"
[ -x "$bin/weft-layers" ] || { echo "prepare.sh: $bin/weft-layers not found" >&2; exit 2; }
mkdir -p "$out" "$(dirname "$library")"

# Woven once, by run.sh's rule (weave_once.sh), so both share the stored layer.
. "$root/examples/single_layer/weave_once.sh"
weave_once prepare.sh "$bin" "$library" "$recipe" "$name"
"$bin/weft-layers" --db "$library" export "$name" --out "$out/layer.k.tmp"
"$bin/weft-layers" --db "$library" --json show "$name" > "$out/layer.json.tmp"

# Card-by-card rewrite (the export is comma-separated free format). k: the keyword, n: the data
# card within it (comments not counted).
awk -v F="$out/layer.k" '
  function want(i, v) { if ($i + 0 != v) { printf "prepare.sh: %s card %d field %d is %s, expected %g\n", k, n, i, $i, v > "/dev/stderr"; bad = 1 } }
  BEGIN { FS = OFS = "," }
  /^\*/ { k = $0; sub(/ *\+? *$/, "", k); n = 0; print; next }
  /^\$/ { print; next }
  {
    n++
    if (k == "*MAT_PLASTIC_KINEMATIC" && n == 1) { want(5, 3.6e9); $5 = "&ysigy"; hit["ysigy"] = 1 }
    else if (k == "*MAT_PLASTIC_KINEMATIC" && n == 2) { want(1, 0); want(2, 0); $1 = "&ysrc"; $2 = "&ysrp"; hit["ysrc"] = 1 }
    else if (k == "*MAT_ORTHOTROPIC_ELASTIC" && n == 1) { want(3, 2.7e10); want(4, 2.7e10); $3 = "&mem_e"; $4 = "&mem_e"; hit["mem_e"] = 1 }
    else if (k == "*MAT_ORTHOTROPIC_ELASTIC" && n == 2) { want(1, 1.134e8); $1 = "&mem_g"; hit["mem_g"] = 1 }
    else if (k == "*CONTACT_AUTOMATIC_SINGLE_SURFACE_ID" && n == 3) { want(1, 0.2); want(2, 0.2); $1 = "&fss"; $2 = "&fss"; hit["fss"] = 1 }
    else if (k == "*CONTACT_AUTOMATIC_SINGLE_SURFACE_ID" && n == 4) { want(1, 0.1); want(2, 0.1); $1 = "&yysfs"; $2 = "&yysfs"; hit["yysfs"] = 1 }
    print
  }
  END {
    if (length(hit) != 6) { print "prepare.sh: the export lacks a card the campaign parametrises (" length(hit) " of 6 found)" > "/dev/stderr"; bad = 1 }
    exit bad
  }' "$out/layer.k.tmp" > "$out/layer_param.k.tmp"
# The cards of the export sit unchanged (and are checked) before these names are used.
mv "$out/layer.k.tmp" "$out/layer.k"
mv "$out/layer.json.tmp" "$out/layer.json"
mv "$out/layer_param.k.tmp" "$out/layer_param.k"
echo "prepare.sh: $out/layer_param.k, layer.json ($name from $library)"
