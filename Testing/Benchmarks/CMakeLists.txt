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
