find_package(Catch2 REQUIRED)
file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(caustic_tests ${test_sources})
target_link_libraries(caustic_tests PRIVATE caustic_core Catch2::Catch2)
target_compile_definitions(caustic_tests PRIVATE CAUSTIC_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  CAUSTIC_BINARY="$<TARGET_FILE:caustic>")
if(caustic_have_cuda)
  target_include_directories(caustic_tests PRIVATE ${CUDAToolkit_INCLUDE_DIRS})
endif()
if(TARGET caustic-view)
  target_compile_definitions(caustic_tests PRIVATE CAUSTIC_VIEW_BINARY="$<TARGET_FILE:caustic-view>")
endif()
add_dependencies(caustic_tests caustic)

# One ctest entry per Catch2 tag group, so ctest labels select them (-L unit, -L render, ...).
# A test that cannot run here (no GPU) prints a line starting with SKIP: and counts as skipped.
function(caustic_test name tags labels)
  add_test(NAME ${name} COMMAND caustic_tests "${tags}" --durations yes)
  set_tests_properties(${name} PROPERTIES LABELS "${labels}" SKIP_REGULAR_EXPRESSION "SKIP:"
    ENVIRONMENT "CAUSTIC_TEST_DATA=${CMAKE_SOURCE_DIR}/tests/data" TIMEOUT 1500)
endfunction()
caustic_test(unit "[unit]" "unit")
caustic_test(scene "[scene]" "scene")
caustic_test(badinput "[badinput]" "badinput")
caustic_test(geometry "[geometry]" "geometry")
caustic_test(kernels "[kernels]" "kernels")
caustic_test(render "[render]" "render")
caustic_test(cli "[cli]" "cli")
caustic_test(cuda "[cuda]" "cuda;gpu")
