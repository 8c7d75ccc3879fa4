find_package(benchmark REQUIRED)

add_executable(talus_micro_bench micro_bench.cpp)
target_link_libraries(talus_micro_bench PRIVATE talus_lib benchmark::benchmark)
target_compile_options(talus_micro_bench PRIVATE ${TALUS_WARNINGS})

add_executable(talus_dense_bench dense_bed_bench.cpp)
target_link_libraries(talus_dense_bench PRIVATE talus_lib)
target_compile_options(talus_dense_bench PRIVATE ${TALUS_WARNINGS})

add_executable(talus_scaling_bench scaling_bench.cpp)
target_link_libraries(talus_scaling_bench PRIVATE talus_lib)
target_compile_options(talus_scaling_bench PRIVATE ${TALUS_WARNINGS})
