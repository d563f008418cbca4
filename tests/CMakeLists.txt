find_package(Catch2 REQUIRED)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(caustic_tests ${test_sources})
target_link_libraries(caustic_tests PRIVATE caustic_core Catch2::Catch2)
target_compile_definitions(caustic_tests PRIVATE CAUSTIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CAUSTIC_BINARY="$<TARGET_FILE:caustic>")
if(TARGET caustic-view)
  target_compile_definitions(caustic_tests PRIVATE CAUSTIC_VIEW_BINARY="$<TARGET_FILE:caustic-view>")
endif()
add_dependencies(caustic_tests caustic)
if(TARGET caustic-mpi)
  add_dependencies(caustic_tests caustic-mpi)
endif()

# One ctest entry per Catch2 tag group, so ctest labels select them (-L unit, -L render, ...).
# A case that cannot run everywhere (no GPU, no preview window, no /proc) prints a line starting
# with SKIP: and returns. It is tagged [may-skip] and a tag of its own, and it is a ctest entry of
# its own whose SKIP: marks it alone as skipped: a label's entry runs its other cases and takes no
# SKIP: for a skip, so a skip can never hide a failure beside it (the [unit] test "every case that
# can skip has a ctest entry of its own" checks the tags against this file).
function(caustic_test name spec labels)
  # -#: each file's name is a tag too ([#test_gather]), so a label can be split by file
  add_test(NAME ${name} COMMAND caustic_tests "${spec}" "-#" --durations yes)
  set_tests_properties(${name} PROPERTIES LABELS "${labels}"
    ENVIRONMENT "CAUSTIC_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data" TIMEOUT 1500)
endfunction()
function(caustic_skippable_test name tag labels)
  caustic_test(${name} "${tag}" "${labels}")
  set_tests_properties(${name} PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP:")
endfunction()
caustic_test(unit "[unit]" "unit")
caustic_test(scene "[scene]" "scene")
caustic_test(badinput "[badinput]" "badinput")
caustic_test(geometry "[geometry]" "geometry")
caustic_test(kernels "[kernels]" "kernels")
# the render label in entries of about equal time, so that two cores share it (the Mitsuba
# references apart)
caustic_test(render "[render]~[#test_microfacet]~[#test_gather]~[#test_envmap]~[#test_plastic]~[#test_roughplastic]~[#test_mitsuba_refs]" "render")
caustic_test(render-gather "[render][#test_microfacet],[render][#test_gather],[render][#test_envmap],[render][#test_plastic],[render][#test_roughplastic]" "render")
caustic_test(render-mitsuba "[render][#test_mitsuba_refs]" "render")
caustic_test(cli "[cli]" "cli")
caustic_test(gui "[gui]~[may-skip]" "gui")
caustic_skippable_test(gui-window "[gui-window]" "gui")
caustic_skippable_test(gui-keys "[gui-keys]" "gui")
caustic_skippable_test(gui-reference "[gui-reference]" "gui")
caustic_skippable_test(gui-frames "[gui-frames]" "gui")
caustic_test(stress "[stress]" "stress")
caustic_test(ppm "[ppm]~[may-skip]" "ppm")
caustic_skippable_test(ppm-memory "[ppm-memory]" "ppm")
caustic_test(stop "[stop]" "stop")
caustic_test(devices "[devices]" "devices")
caustic_skippable_test(mpi-image "[mpi-image]" "mpi")
caustic_skippable_test(mpi-failure "[mpi-failure]" "mpi")
caustic_skippable_test(mpi-checkpoint "[mpi-checkpoint]" "mpi")
caustic_skippable_test(nvrtc "[nvrtc-build]" "nvrtc")
caustic_skippable_test(cuda-render "[cuda-render]" "cuda;gpu")
caustic_skippable_test(cuda-photon "[cuda-photon]" "cuda;gpu")
caustic_skippable_test(cuda-ppm "[cuda-ppm]" "cuda;gpu")

# The longest entries first (ctest -j runs higher COST first; a fresh clone has no timings of
# its own yet): seconds of a clean CI run on two cores, so the last entries to start are short
# and the two cores finish together.
set_tests_properties(render PROPERTIES COST 100)
set_tests_properties(render-gather PROPERTIES COST 90)
set_tests_properties(ppm PROPERTIES COST 140)
set_tests_properties(nvrtc PROPERTIES COST 60)
set_tests_properties(cli PROPERTIES COST 47)
# eleven kernels built for the Mitsuba references: started after the longest entries, not last
set_tests_properties(render-mitsuba PROPERTIES COST 70)
set_tests_properties(stop PROPERTIES COST 41)
set_tests_properties(stress PROPERTIES COST 23)
set_tests_properties(kernels PROPERTIES COST 19)
set_tests_properties(gui-frames PROPERTIES COST 11)
