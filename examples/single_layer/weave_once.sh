# Sourced by examples/single_layer/run.sh and examples/single_layer_gap/prepare.sh, so that both
# weave a layer by one rule and share the stored one.
#
# weave_once TAG BIN LIBRARY RECIPE NAME: weaves RECIPE into LIBRARY as NAME unless a layer of
# that name is stored from the same recipe (sha256 of its text) by the same weaver version (its
# report's weaver_version; none stored: 1), since the same recipe with another weaver gives
# another layer. TAG prefixes the messages.
weave_once() {
  local tag="$1" bin="$2" library="$3" recipe="$4" name="$5"
  local want_hash shown have_hash have_ver want_ver why replace
  want_hash="$(sha256sum "$recipe" | cut -d' ' -f1)"
  shown="$("$bin/weft-layers" --db "$library" --json show "$name" 2>/dev/null || true)"
  have_hash="$(printf '%s\n' "$shown" | sed -n 's/^ *"recipe_hash": *"\([0-9a-f]*\)".*/\1/p')"
  have_ver="$(printf '%s\n' "$shown" | sed -n 's/^ *"weaver_version": *\([0-9]*\).*/\1/p' | head -1)"
  [ -n "$have_hash" ] && [ -z "$have_ver" ] && have_ver=1
  want_ver="$("$bin/weft-layers" --json version | sed -n 's/^ *"weaver_version": *\([0-9]*\).*/\1/p')"
  if [ "$have_hash" != "$want_hash" ] || [ "$have_ver" != "$want_ver" ]; then
    why="(minutes for the full layer)"
    [ -n "$have_hash" ] && [ "$have_hash" = "$want_hash" ] &&
      why="again: the stored one is of weaver version $have_ver, this weaver is $want_ver"
    echo "$tag: weaving $name from $(basename "$recipe") into $library $why"
    replace=""; [ -n "$have_hash" ] && replace="--replace"
    "$bin/weft-layers" --db "$library" weave "$recipe" --name "$name" --quiet $replace
  else
    echo "$tag: layer $name from $library (recipe and weaver version $have_ver unchanged)"
  fi
}
