# The fuzz driver of the filter (see Documentation/Reliability.md).
# ITAO_ENABLE_LIBFUZZER (clang only) builds it as a libFuzzer target; otherwise
# it is a standalone program that feeds seeded pseudo-random inputs.
option(ITAO_ENABLE_LIBFUZZER "Build Testing/Fuzz as a libFuzzer target (needs clang)" OFF)

add_executable(itao_fuzz FuzzFilter.cxx)
target_link_libraries(itao_fuzz PRIVATE
  ITAO::Filters ITAOCore VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel)
if (ITAO_ENABLE_LIBFUZZER)
  if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "ITAO_ENABLE_LIBFUZZER needs clang (CMAKE_CXX_COMPILER=clang++)")
  endif ()
  target_compile_definitions(itao_fuzz PRIVATE ITAO_LIBFUZZER)
  target_compile_options(itao_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(itao_fuzz PRIVATE -fsanitize=fuzzer)
else ()
  # A short seeded run in the suite (also under the sanitizers in CI).
  add_test(NAME FuzzFilterSmoke COMMAND itao_fuzz --seed 1 --runs 150)
  set_tests_properties(FuzzFilterSmoke PROPERTIES LABELS "fast;fuzz")
  # A case found by a longer run: a hostile DistanceFactor clamped by its
  # setter, then the run repeated; the repeat must have the same setting.
  add_test(NAME FuzzFilterRepeatClamped COMMAND itao_fuzz --seed 20261225 --skip 4675 --runs 1)
  set_tests_properties(FuzzFilterRepeatClamped PROPERTIES LABELS "fast;fuzz")
endif ()

# The input side of itao (issue 24): a generator of truncated, bit-flipped and
# crafted files of every format itao reads, run through ITAO's readers in
# process and through the itao program (see Documentation/Reliability.md).
add_executable(itao_fuzz_inputs FuzzInputs.cxx)
target_link_libraries(itao_fuzz_inputs PRIVATE
  ITAOCore ITAO::opencv VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel
  VTK::IOGeometry VTK::IOPLY VTK::IOXML VTK::IOLegacy)
# About 150 itao runs (100 mutated, the seeds and the crafted files) and 4000
# reader cases: under a minute in the normal build. Under the sanitizers itao
# runs several times slower and the in-process reader cases are what ASan is
# for: 30 mutated itao runs there.
if (ITAO_ENABLE_SANITIZERS)
  set(_itao_fuzz_input_runs 30)
else ()
  set(_itao_fuzz_input_runs 100)
endif ()
add_test(NAME FuzzInputsSmoke
  COMMAND itao_fuzz_inputs --itao $<TARGET_FILE:itao> --seed 1 --runs ${_itao_fuzz_input_runs}
          --in-process 4000 --keep ${CMAKE_CURRENT_BINARY_DIR}/fuzz-failures)
set_tests_properties(FuzzInputsSmoke PROPERTIES LABELS "fast;fuzz;reliability" TIMEOUT 600)
