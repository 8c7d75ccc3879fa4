add_executable(talus main.cpp)
target_link_libraries(talus PRIVATE talus_lib CLI11::CLI11)
target_compile_options(talus PRIVATE ${TALUS_WARNINGS})
