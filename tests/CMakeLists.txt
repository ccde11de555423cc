# The GoogleTest suite: the unit tests (per plugin and core unit), labelled `unit`, and the
# end-to-end tests on the decks, labelled `e2e`, in two executables, so that a sanitizer build
# builds and runs only the first (with the corpus: ctest -L 'unit|hostile'). ctest sees every
# test case separately through gtest_discover_tests.
find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB_RECURSE CSPM_TEST_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/plugins/*.cpp)
file(GLOB CSPM_E2E_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/e2e/*.cpp)
add_library(cspm_test_support STATIC support.cpp)
add_executable(cspm_tests ${CSPM_TEST_SOURCES})
add_executable(cspm_e2e_tests ${CSPM_E2E_TEST_SOURCES})
foreach(target cspm_test_support cspm_tests cspm_e2e_tests)
  # The core's internal headers too (core/internal): the tests of its machinery need them.
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
    ${PROJECT_SOURCE_DIR}/core/internal)
  target_link_libraries(${target} PRIVATE cspm_core cspm_warnings GTest::gtest_main
    VTK::CommonCore VTK::CommonDataModel VTK::IOXML nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    CSPM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CSPM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CSPM_PROGRAM="$<TARGET_FILE:cspm>" CSPM_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures"
    BOOST_BIND_GLOBAL_PLACEHOLDERS)  # property_tree includes the deprecated boost/bind.hpp
endforeach()
target_link_libraries(cspm_tests PRIVATE cspm_test_support)
target_link_libraries(cspm_e2e_tests PRIVATE cspm_test_support)
add_dependencies(cspm_tests cspm)
add_dependencies(cspm_e2e_tests cspm_tests)  # and so everything the unit tests need

# Plugin libraries the tests need: a wrong ABI version, a valid library outside the default
# folders, a stabilizer that checks the set-up's thread count. They are not in the plugin
# folder, so only tests that name them load them.
foreach(fixture bad_abi extra_kernel thread_check)
  if(fixture STREQUAL bad_abi)  # its own descriptor, with a wrong ABI version
    cspm_add_plugin(cspm_fixture_${fixture} NO_DESCRIPTOR fixtures/${fixture}.cpp)
  else()
    cspm_add_plugin(cspm_fixture_${fixture} fixtures/${fixture}.cpp)
  endif()
  set_target_properties(cspm_fixture_${fixture} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
  add_dependencies(cspm_tests cspm_fixture_${fixture})
endforeach()
# The hostile corpus's plugin libraries (tests/hostile): one that throws where told to, and
# four with a broken descriptor (a null one, a null register function, registrations throwing).
cspm_add_plugin(cspm_fixture_hostile_throws fixtures/hostile_throws.cpp)
set(CSPM_HOSTILE_FIXTURES cspm_fixture_hostile_throws)
foreach(case 1 2 3 4)
  cspm_add_plugin(cspm_fixture_hostile_descriptor${case} NO_DESCRIPTOR
                  fixtures/hostile_descriptors.cpp)
  target_compile_definitions(cspm_fixture_hostile_descriptor${case} PRIVATE FIXTURE_CASE=${case})
  list(APPEND CSPM_HOSTILE_FIXTURES cspm_fixture_hostile_descriptor${case})
endforeach()
foreach(fixture IN LISTS CSPM_HOSTILE_FIXTURES)
  set_target_properties(${fixture} PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR}/fixtures)
  add_dependencies(cspm_tests ${fixture})
endforeach()

# The hostile-input corpus (tests/hostile/cases.txt, one line per case): each its own ctest,
# labelled `hostile` (a sanitizer build runs them with ctest -L hostile).
# Only the names are matched (the lines hold ';' and '[', which CMake lists would split at).
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases.txt CSPM_HOSTILE_TABLE)
string(REGEX MATCHALL "\n[a-z0-9_-]+ *[|]" CSPM_HOSTILE_NAMES "\n${CSPM_HOSTILE_TABLE}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases.txt)
foreach(name IN LISTS CSPM_HOSTILE_NAMES)
  string(REGEX REPLACE "[\n |]" "" name "${name}")
  add_test(NAME Hostile.${name}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/run_case.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases.txt ${name} $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/fixtures ${CMAKE_CURRENT_BINARY_DIR}/scratch/hostile)
  set_tests_properties(Hostile.${name} PROPERTIES LABELS hostile TIMEOUT 60)
endforeach()
# A full disk at every frame (a small tmpfs in a private mount namespace, else RLIMIT_FSIZE).
add_test(NAME Hostile.FullDiskAtEveryFrame
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile/test_full_disk.sh $<TARGET_FILE:cspm>
          ${CMAKE_CURRENT_SOURCE_DIR}/hostile/cases ${CMAKE_CURRENT_BINARY_DIR}/scratch/full_disk)
set_tests_properties(Hostile.FullDiskAtEveryFrame PROPERTIES LABELS hostile TIMEOUT 120)

foreach(family IN LISTS CSPM_PLUGIN_FAMILIES)
  if(TARGET cspm_${family})
    add_dependencies(cspm_tests cspm_${family})
  endif()
endforeach()

# No OMP_NUM_THREADS: runs pick their thread count from their size (ctest -j2 already fills the
# cores); the thread-independence tests pass --threads explicitly.
# A time limit per test: a thread that never wakes fails its test instead of holding the suite.
gtest_discover_tests(cspm_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS unit)
gtest_discover_tests(cspm_e2e_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS e2e)

# Install test: cmake --install to a scratch prefix, build the out-of-tree plugin example from
# the installed share/cspm/examples/custom_motion against it, run its deck (tests/install/).
add_test(NAME Install.OutOfTreePluginExample
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/scratch/install)
set_tests_properties(Install.OutOfTreePluginExample PROPERTIES TIMEOUT 300)

# Checkpoint and restart: runs killed with SIGKILL at random moments and resumed end with the
# files of an uninterrupted run, byte for byte; SIGTERM; bad checkpoints (docs/user/outputs.md).
add_test(NAME Scripts.RestartAfterKill
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_restart.sh $<TARGET_FILE:cspm>
          ${CMAKE_CURRENT_BINARY_DIR}/scratch/restart)
set_tests_properties(Scripts.RestartAfterKill PROPERTIES TIMEOUT 120)

# Plot script test: short runs plotted by share/scripts/plot_run.py (/usr/bin/python3 with numpy,
# matplotlib, vtk); skipped (77) when those are missing.
add_test(NAME Scripts.PlotRun
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_plot_run.sh $<TARGET_FILE:cspm>
          ${CMAKE_CURRENT_BINARY_DIR}/scratch/plot_run)
set_tests_properties(Scripts.PlotRun PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# The benchmark scripts (share/scripts/thread_scaling.sh, ab_bench.sh): one short round each;
# skipped (77) without 2 cores.
add_test(NAME Scripts.BenchScripts
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_bench_scripts.sh $<TARGET_FILE:cspm>)
set_tests_properties(Scripts.BenchScripts PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)
# share/scripts/tube_startup.py (accuracy_tube.md's fan fit) on synthetic runs: plain python3.
add_test(NAME Scripts.TubeStartup
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_tube_startup.py)
# The ParaView script must at least compile where ParaView cannot be had (Scripts.ParaView skips).
add_test(NAME Scripts.ParaViewStateCompiles
  COMMAND /usr/bin/python3 -c "import ast, sys; ast.parse(open(sys.argv[1]).read(), sys.argv[1])"
          ${PROJECT_SOURCE_DIR}/share/scripts/paraview_state.py)
# The shipped decks' outputs in Debian's ParaView 5.11 (pvpython under xvfb-run), unpacked into
# build/paraview by tests/scripts/get_paraview.sh (python3-paraview conflicts with libvtk9-dev):
# time steps, arrays, walls, share/scripts/paraview_state.py's screenshots and state file.
# Skipped (77) where ParaView, Xvfb or matplotlib cannot be had, except under CI=true.
add_test(NAME Scripts.ParaView
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_paraview.sh $<TARGET_FILE:cspm>
          ${CMAKE_CURRENT_BINARY_DIR}/scratch/paraview)
set_tests_properties(Scripts.ParaView PROPERTIES TIMEOUT 900 SKIP_RETURN_CODE 77
  ENVIRONMENT CSPM_PARAVIEW_DIR=${PROJECT_BINARY_DIR}/paraview)

# Study charts test: a tiny `cspm study` charted by share/scripts/plot_study.py (numpy, matplotlib);
# skipped (77) when those are missing.
add_test(NAME Scripts.PlotStudy
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_plot_study.sh $<TARGET_FILE:cspm>
          ${CMAKE_CURRENT_BINARY_DIR}/scratch/plot_study)
set_tests_properties(Scripts.PlotStudy PROPERTIES TIMEOUT 120 SKIP_RETURN_CODE 77)

# The plugin ABI number covers the public headers: a change of their code without a bump of
# CSPM_PLUGIN_ABI_VERSION (and a CHANGELOG.md entry) fails (docs/developer/abi-policy.md).
add_test(NAME Abi.PublicHeadersChecksum
  COMMAND ${CMAKE_COMMAND} -E env CXX=${CMAKE_CXX_COMPILER}
          bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_abi_checksum.sh ${PROJECT_SOURCE_DIR})

# The plugin reference docs/reference/plugins.md is `cspm plugins --format markdown` of the
# registry: a stale checked-in copy fails with the difference and the regeneration command.
add_test(NAME Docs.PluginReferenceUpToDate
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/test_plugin_reference.sh $<TARGET_FILE:cspm>
          ${PROJECT_SOURCE_DIR}/docs/reference/plugins.md)
set_tests_properties(Docs.PluginReferenceUpToDate PROPERTIES TIMEOUT 60)

# A boundary plugin written from docs/plugin-guide.md alone, built against an installed cspm.
add_test(NAME Install.PartialSlipFromGuide
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_partial_slip.sh ${PROJECT_BINARY_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/scratch/partial_slip)
set_tests_properties(Install.PartialSlipFromGuide PROPERTIES TIMEOUT 300)

# Distributed runs on MPI (CSPM_MPI builds only; docs/developer/distributed.md): 1, 2 and 4
# ranks give the single process's final.csv; the .pvtu frames read back; every plugin; resumed
# checkpoints; a killed rank ends the run. 4 ranks on 2 cores: mpirun --oversubscribe.
if(CSPM_MPI)
  add_test(NAME Mpi.ShockTube1D
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_ranks.sh $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_tube ${PROJECT_SOURCE_DIR}/share/decks/shock_tube_1d.ini)
  # 50 of the 500 steps: the shock crosses several cuts; the mirror ghosts of the box's walls.
  add_test(NAME Mpi.Explosion2DFree
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_ranks.sh $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_explosion
            ${PROJECT_SOURCE_DIR}/share/decks/explosion_2d_free.ini --pvtu
            --set simulation.t_end=0.05 --set output.times=0.02)
  # The plate: pairs across it filtered, its ghosts, the shock on it by t = 0.1.
  add_test(NAME Mpi.Explosion2DFiniteWall
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_ranks.sh $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_finite_wall
            ${PROJECT_SOURCE_DIR}/share/decks/explosion_2d_finite_wall.ini
            --set simulation.t_end=0.1 --set output.times=0.05)
  # 3D on a coarse lattice (8000 particles, 20 steps).
  add_test(NAME Mpi.Explosion3DFree
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_ranks.sh $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_3d
            ${PROJECT_SOURCE_DIR}/share/decks/explosion_3d_free.ini --pvtu
            --set scene.spacing=0.15 --set simulation.t_end=0.05 --set output.times=0.025)
  # Every shipped plugin, a symmetry plane and the out-of-tree example, on 3 ranks.
  add_test(NAME Mpi.EveryPlugin
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_plugins.sh ${PROJECT_BINARY_DIR}
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_plugins ${PROJECT_SOURCE_DIR}/share/decks)
  # A checkpoint written on 2 ranks, resumed on 4 and on 1 (SIGTERM, SIGKILL).
  add_test(NAME Mpi.ResumeOnOtherRanks
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_resume.sh $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_resume
            ${PROJECT_SOURCE_DIR}/share/decks/explosion_2d_free.ini
            --set simulation.t_end=0.1 --set output.times=0.05)
  add_test(NAME Mpi.KilledRankEndsTheRun
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/test_kill_rank.sh $<TARGET_FILE:cspm>
            ${CMAKE_CURRENT_BINARY_DIR}/scratch/mpi_kill ${PROJECT_SOURCE_DIR}/share/decks/explosion_2d_free.ini)
  set_tests_properties(Mpi.ShockTube1D Mpi.Explosion2DFree Mpi.Explosion2DFiniteWall
                       Mpi.Explosion3DFree Mpi.EveryPlugin Mpi.ResumeOnOtherRanks
                       Mpi.KilledRankEndsTheRun
                       PROPERTIES LABELS mpi TIMEOUT 300 RUN_SERIAL ON)
endif()
