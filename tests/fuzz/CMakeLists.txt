# Fuzz targets (README.md here): one per reader of untrusted bytes, NAME_fuzzer.cc defining
# LLVMFuzzerTestOneInput, its seed corpus in corpus/NAME/. The ctest test fuzz.NAME (label fuzz)
# runs the corpus through the target:
#  - a fuzz build (VOXSTORE_FUZZING: clang, -DVOXSTORE_BUILD_FUZZERS=ON) links each target with
#    libFuzzer into NAME_fuzzer, and the test is that binary with -runs=0;
#  - any other test build links each with replay_main.cc into NAME_replay.
# write_seeds writes the engine's files that make_corpora.sh turns into the binary seeds.

# `fuzzers`: every NAME_fuzzer, what .ci/run's fuzz stage builds.
if(VOXSTORE_FUZZING)
  add_custom_target(fuzzers)
endif()

# voxstore_fuzz_target(NAME LIBS...)
function(voxstore_fuzz_target name)
  set(corpus "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
  if(VOXSTORE_FUZZING)
    add_executable(${name}_fuzzer ${name}_fuzzer.cc)
    target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz.${name} COMMAND ${name}_fuzzer -runs=0 ${corpus})
    set(target ${name}_fuzzer)
    add_dependencies(fuzzers ${target})
  else()
    add_executable(${name}_replay ${name}_fuzzer.cc replay_main.cc)
    add_test(NAME fuzz.${name} COMMAND ${name}_replay ${corpus})
    set(target ${name}_replay)
  endif()
  target_link_libraries(${target} PRIVATE ${ARGN})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz)
endfunction()

voxstore_fuzz_target(nrrd_header voxstore_storage)
voxstore_fuzz_target(metaimage_header voxstore_storage)
voxstore_fuzz_target(gzip_stream voxstore_storage)
voxstore_fuzz_target(zstd_stream voxstore_storage)
voxstore_fuzz_target(catalog voxstore_index)
voxstore_fuzz_target(index_blob voxstore_index)
voxstore_fuzz_target(brick_file voxstore_storage)
voxstore_fuzz_target(metacell_map voxstore_index)
voxstore_fuzz_target(histogram voxstore_index)
voxstore_fuzz_target(gradient_ranges voxstore_index)
voxstore_fuzz_target(block_file voxstore_storage)
voxstore_fuzz_target(spatial_index voxstore_index)
voxstore_fuzz_target(transfer_function voxstore_render)
voxstore_fuzz_target(camera voxstore_render)
voxstore_fuzz_target(ply voxstore_query)
voxstore_fuzz_target(serve_request voxstore_tools nlohmann_json::nlohmann_json)
if(VOXSTORE_HAVE_NIFTI)
  voxstore_fuzz_target(nifti_header voxstore_storage)
endif()
if(VOXSTORE_HAVE_TIFF)
  voxstore_fuzz_target(tiff_stack voxstore_storage)
endif()

add_executable(write_seeds write_seeds.cc)
target_link_libraries(write_seeds PRIVATE voxstore_render voxstore_query voxstore_index)
