#!/usr/bin/env bash
# Installs a build to a temporary prefix and runs the installed twintrace from another folder:
# the data (scenes, references + manifest, presets, thesis tables) must come from
# PREFIX/share/twintrace, found relative to the executable, with no source tree in reach (and
# none consulted: the build's record of its source tree is not used by an installed binary).
#   tools/test_install.sh BUILD_DIR
set -euo pipefail
build=$(cd "${1:?usage: test_install.sh BUILD_DIR}" && pwd)
tmp=$(mktemp -d /tmp/tt_install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
cmake --install "$build" --prefix "$prefix" >/dev/null
for f in bin/twintrace lib/twintrace/libtwintrace_oiio.so share/twintrace/reference/manifest.txt share/twintrace/reference/scene1.png \
         share/twintrace/scenes/scene1_config.xml share/twintrace/tools/presets.txt \
         share/twintrace/tools/thesis_tables.txt; do
  [ -e "$prefix/$f" ] || { echo "test_install: $f is not installed" >&2; exit 1; }
done
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"
tt="$prefix/bin/twintrace"
"$tt" --version
# Reading images (regress, diff) opens the OpenImageIO module from PREFIX/lib/twintrace.
# The default manifest: the installed one (nothing in this folder, no source tree above it).
"$tt" regress --quiet
# --root names the data folder explicitly; any folder works.
"$tt" regress --quiet --root "$prefix/share/twintrace" --filter scene3
# The presets and scenes are found too.
"$tt" bench --list-presets >/dev/null
"$tt" render "$prefix/share/twintrace/scenes/scene2_config.xml" --width 32 --height 24 --preset lossless -o x.png
# ... the installed module, not the build tree's, for a format read through OpenImageIO (PNG and
# EXR are read without it).
oiiotool x.png -o x.tif
opened=$(LD_DEBUG=files "$tt" diff x.tif x.tif 2>&1 >/dev/null)
grep -q "file=$prefix/lib/twintrace/libtwintrace_oiio.so" <<<"$opened" ||
  { echo "test_install: diff did not open $prefix/lib/twintrace/libtwintrace_oiio.so" >&2; exit 1; }
# The installed binary never reaches back into the source tree it was built from (the build's
# record of it serves only binaries in their build folder): without its installed presets file,
# the presets are missing.
rm "$prefix/share/twintrace/tools/presets.txt"
if out=$(env -u TWINTRACE_DATA "$tt" bench --list-presets 2>&1); then
  echo "test_install: the installed binary found presets without share/twintrace/tools/presets.txt:" >&2
  echo "$out" >&2
  exit 1
fi
grep -q "cannot read the presets file" <<<"$out" || { echo "test_install: $out" >&2; exit 1; }
echo "test_install: ok"
