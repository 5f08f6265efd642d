# Sourced by the bench scripts that tabulate every shared dataset. Needs $voxstore, $data, $scratch.
# for_each_shared_dataset FN: ingests each dataset folder of $data (its *.raw.zst files as time steps
# 0, 1, …) into $scratch/NAME with the options in the array $ingest_flags (if set), calls FN NAME
# STORE, then removes the store.
for_each_shared_dataset() {
  local dir name t input
  for dir in "$data"/*/; do
    name=$(basename "$dir")
    t=0
    for input in "$dir"*.raw.zst; do
      "$voxstore" ingest --input "$input" --store "$scratch/$name" --timestep "$t" \
        ${ingest_flags[@]+"${ingest_flags[@]}"} >/dev/null
      t=$((t + 1))
    done
    "$1" "$name" "$scratch/$name"
    rm -rf "${scratch:?}/$name"
  done
}
