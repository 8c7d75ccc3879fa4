add_library(talus_lib STATIC
  talus/state/particle_store.cpp
  talus/state/pair_table.cpp
  talus/geometry/cross_section.cpp
  talus/geometry/base_profile.cpp
  talus/geometry/chute_surface.cpp
  talus/geometry/chute.cpp
  talus/insert/composition.cpp
  talus/insert/random_fill.cpp
  talus/insert/roughness.cpp
  talus/insert/exit_removal.cpp
  talus/insert/inflow.cpp
  talus/measure/collection.cpp
  talus/measure/section_monitor.cpp
  talus/measure/fill_depth.cpp
  talus/sim/chute_run.cpp
  talus/sweep/sweep_spec.cpp
  talus/sweep/sweep_runner.cpp
  talus/sweep/sweep_table.cpp
  talus/sweep/sweep.cpp
  talus/integrate/velocity_verlet.cpp
  talus/neighbor/cell_grid.cpp
  talus/neighbor/verlet_list.cpp
  talus/neighbor/wall_candidates.cpp
  talus/contact/force_loops.cpp
  talus/sim/simulation.cpp
  talus/sim/runner.cpp
  talus/sim/checkpointer.cpp
  talus/sim/run_case.cpp
  talus/io/toml_reader.cpp
  talus/io/case_file.cpp
  talus/io/chute_case.cpp
  talus/io/lammps_dump.cpp
  talus/io/chute_output.cpp
  talus/io/figures.cpp
  talus/io/check_report.cpp
  talus/io/atomic_file.cpp
  talus/io/checkpoint_file.cpp
  talus/io/trajectory_writer.cpp
  talus/io/vtk_writer.cpp
  talus/io/progress.cpp
  talus/io/summary.cpp
)
target_include_directories(talus_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(talus_lib PUBLIC TALUS_VERSION="${PROJECT_VERSION}"
  PRIVATE TALUS_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")
target_link_libraries(talus_lib PUBLIC tomlplusplus::tomlplusplus fmt::fmt OpenMP::OpenMP_CXX ZLIB::ZLIB)
target_compile_options(talus_lib PRIVATE ${TALUS_WARNINGS})
