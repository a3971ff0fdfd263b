# libFuzzer targets (XF_BUILD_FUZZERS=ON, clang only; the top-level CMakeLists instruments every
# target with -fsanitize=fuzzer-no-link,address,undefined). scripts/fuzz.sh configures build/fuzz,
# builds both and runs each for N seconds with the seed corpus and dictionary here.
#   xf_fuzz_load     xf::load_face_from_memory over arbitrary bytes (corpus/load, gltf.dict)
#   xf_fuzz_restore  World::restore over arbitrary bytes, in a world with every component installed
#                    (seeded with its own snapshot: XF_FUZZ_WRITE_SEED=<file> writes it)
foreach(fuzzer load restore)
  add_executable(xf_fuzz_${fuzzer} fuzz_${fuzzer}.cpp)
  target_link_libraries(xf_fuzz_${fuzzer} PRIVATE xf::assets)
  target_link_options(xf_fuzz_${fuzzer} PRIVATE -fsanitize=fuzzer,address,undefined)
  xf_configure_target(xf_fuzz_${fuzzer})
endforeach()
target_link_libraries(xf_fuzz_restore PRIVATE xf::extreme_face)
