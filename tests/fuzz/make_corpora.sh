#!/usr/bin/env bash
# Rewrites the seeds of tests/fuzz/corpus/ that the engine writes: make_corpora.sh BUILD_DIR, where
# BUILD_DIR has write_seeds built (any build with tests or fuzzers on). Leaves alone the seeds
# written by hand (transfer functions) and the regression inputs of crashes found (crash-*).
# The volume seeds wrap write_seeds' 9³ sphere in the headers of the formats (README.md, "Seeds").
set -euo pipefail
build=$(cd "$1" && pwd)
cd "$(dirname "$0")"
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$build/tests/fuzz/write_seeds" "$out"

seed() {  # seed TARGET NAME < bytes
  mkdir -p "corpus/$1"
  cat >"corpus/$1/$2"
}
raw="$out/sphere_9x9x9_uint8.raw"
nrrd() {  # nrrd ENCODING: the header of an attached-data NRRD of the sphere
  printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 9 9 9\nspacings: 1 1 1\nendian: little\nencoding: %s\n\n' "$1"
}
mha() {  # mha [compressed]: the header of an .mha of the sphere
  printf 'ObjectType = Image\nNDims = 3\nDimSize = 9 9 9\nElementType = MET_UCHAR\nElementSpacing = 1 1 1\n'
  if [ $# -gt 0 ]; then printf 'CompressedData = True\n'; fi
  printf 'ElementDataFile = LOCAL\n'
}
zlib() { python3 -c 'import sys, zlib; sys.stdout.buffer.write(zlib.compress(sys.stdin.buffer.read(), 9))'; }
{ nrrd raw; cat "$raw"; } | seed nrrd_header raw.nrrd
{ nrrd gzip; gzip -9n <"$raw"; } | seed nrrd_header gzip.nrrd
{ mha; cat "$raw"; } | seed metaimage_header raw.mha
{ mha compressed; zlib <"$raw"; } | seed metaimage_header zlib.mha
gzip -9n <"$raw" | seed gzip_stream sphere.gz
zstd -q -19 --no-check <"$raw" | seed zstd_stream sphere.zst
zstd -q -1 --check <"$raw" | seed zstd_stream sphere_checked.zst
# NIfTI and TIFF seeds: the sphere written by nibabel and tifffile (the formats' own writers).
/usr/bin/python3 write_format_seeds.py "$raw" corpus

# catalog: the store's catalog.json, NUL, partitions.json, NUL, a partition's catalog.json.
seed catalog plain <"$out/store/catalog.json"
{ cat "$out/store_parts/catalog.json"; printf '\0'; cat "$out/store_parts/partitions.json"; printf '\0'
  cat "$out/store_parts/part-000/catalog.json"; } | seed catalog partitioned
for store in store store_zstd; do
  step=$(ls -d "$out/$store"/t0*)
  tail -c +49 "$step/index" | seed index_blob "$store"  # the blob's payload, after its 48-byte header
  seed brick_file "$store" <"$step/bricks"
  seed metacell_map "$store" <"$step/metacells"
  tail -c +49 "$step/histogram" | seed histogram "$store"
  tail -c +49 "$step/gradient_ranges" | seed gradient_ranges "$store"
done
seed block_file blocks8 <"$out/blocks/blocks8.vxb"
seed spatial_index spatial8 <"$out/blocks/spatial8.vxs"
seed ply mesh <"$out/mesh.ply"
seed ply mesh_normals <"$out/mesh_normals.ply"
seed camera camera <"$out/camera.json"
