# On-demand benchmarks (not built by default, never run by ctest):
#   cmake -S . -B build -DITAO_BUILD_BENCHMARKS=ON && cmake --build build --target itao_benchmark
#   Testing/Benchmarks/run_benchmarks.sh build
add_executable(itao_benchmark itao_benchmark.cxx)
target_link_libraries(itao_benchmark PRIVATE
  ITAO::Filters ITAOCore
  VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersModeling
  VTK::IOGeometry VTK::IOPLY VTK::IOXML)

# Ids above 2^24 stay exact on both backends (issue 6): too big for CI.
add_executable(itao_large_ids LargeCellIds.cxx)
target_link_libraries(itao_large_ids PRIVATE ITAOCore)

# A plain streaming read of the estimator's sample bytes (RESULTS.md: what Build is bound by).
add_executable(itao_stream_read StreamRead.cxx)
find_package(Threads REQUIRED)
target_link_libraries(itao_stream_read PRIVATE Threads::Threads)
target_compile_options(itao_stream_read PRIVATE -O3 -march=native -mprefer-vector-width=512 -funroll-loops)

# The first touch of fresh memory against writing it again (RESULTS.md: the filter's page faults).
add_executable(itao_page_faults PageFaults.cxx)
target_compile_options(itao_page_faults PRIVATE -O2)
