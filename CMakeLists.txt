cmake_minimum_required(VERSION 3.20)
project(caustic VERSION 0.1.0 LANGUAGES C CXX)

set(CAUSTIC_CUDA AUTO CACHE STRING "CUDA backend (NVRTC + driver API, loaded at run time; no toolkit needed): AUTO, ON or OFF")
set(CAUSTIC_GUI AUTO CACHE STRING "caustic-view preview window (GLFW + OpenGL): AUTO, ON or OFF")
set_property(CACHE CAUSTIC_CUDA PROPERTY STRINGS AUTO ON OFF)
set(CAUSTIC_MPI AUTO CACHE STRING "caustic-mpi, renders over the ranks of an MPI job (Open MPI): AUTO, ON or OFF")
set_property(CACHE CAUSTIC_GUI PROPERTY STRINGS AUTO ON OFF)
set_property(CACHE CAUSTIC_MPI PROPERTY STRINGS AUTO ON OFF)
option(CAUSTIC_TESTS "Build the tests" ON)
option(CAUSTIC_FUZZ "Build the libFuzzer targets of the scene loaders (clang only)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

find_package(OpenCL REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(pugixml REQUIRED)
find_package(tinyobjloader REQUIRED)
find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_path(TINYEXR_INCLUDE_DIR tinyexr.h REQUIRED)
find_library(TINYEXR_LIBRARY tinyexr REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 REQUIRED)
find_package(ZLIB REQUIRED)

# ---- CUDA: no toolkit needed to build; the driver (libcuda.so.1) and NVRTC are dlopen'ed at run
# time, their few types and entry points declared in host/device/cuda_api.h
set(caustic_have_cuda OFF)
if(NOT CAUSTIC_CUDA STREQUAL "OFF")
  set(caustic_have_cuda ON)
endif()
message(STATUS "caustic: CUDA backend ${caustic_have_cuda}")

# ---- kernel sources embedded into the binary
set(embedded_cpp "${CMAKE_BINARY_DIR}/generated/embedded_kernels.cpp")
file(GLOB_RECURSE kernel_files CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/cl/*.h" "${CMAKE_SOURCE_DIR}/cl/*.cl"
     "${CMAKE_SOURCE_DIR}/cuda/*.h")
add_custom_command(OUTPUT "${embedded_cpp}"
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DOUT=${embedded_cpp} -P ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  DEPENDS ${kernel_files} ${CMAKE_SOURCE_DIR}/cmake/embed_kernels.cmake
  COMMENT "Embedding kernel sources")

set(version_h "${CMAKE_BINARY_DIR}/generated/caustic_version.h")
add_custom_target(caustic_version
  COMMAND ${CMAKE_COMMAND} -DROOT=${CMAKE_SOURCE_DIR} -DOUT=${version_h} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${version_h} COMMENT "Stamping the commit")

file(GLOB core_sources CONFIGURE_DEPENDS
  host/device/*.cpp host/scene/*.cpp host/render/*.cpp host/render/photon/*.cpp host/render/integrators/*.cpp
  host/common/*.cpp host/app/*.cpp)
if(NOT caustic_have_cuda)
  list(FILTER core_sources EXCLUDE REGEX "host/device/cuda_.*\\.cpp$")
endif()
add_library(caustic_core STATIC ${core_sources} "${embedded_cpp}")
target_include_directories(caustic_core PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/host
  ${CMAKE_SOURCE_DIR}/host/device ${GLM_INCLUDE_DIR} ${STB_INCLUDE_DIR} ${TINYEXR_INCLUDE_DIR})
add_dependencies(caustic_core caustic_version)
target_include_directories(caustic_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(caustic_core PUBLIC CAUSTIC_VERSION="${PROJECT_VERSION}"
  CL_TARGET_OPENCL_VERSION=120 GLM_FORCE_XYZW_ONLY)
target_link_libraries(caustic_core PUBLIC OpenCL::OpenCL pugixml::pugixml tinyobjloader::tinyobjloader
  ${STB_LIBRARY} ${TINYEXR_LIBRARY} ZLIB::ZLIB Threads::Threads ${CMAKE_DL_LIBS})
if(caustic_have_cuda)
  # where scripts/install-deps.sh puts NVRTC from PyPI for machines without a CUDA toolkit
  target_compile_definitions(caustic_core PUBLIC CAUSTIC_HAVE_CUDA=1 CAUSTIC_NVRTC_DIR="${CMAKE_BINARY_DIR}/nvrtc")
endif()

# ---- every cl/ header and program root compiles alone (it includes what it uses), as host C++ through the C++
# prelude, -Wundef making a feature flag read before features.h an error: one tiny translation
# unit per header, built with everything else (the nvrtc test does the same through NVRTC)
file(GLOB_RECURSE cl_headers RELATIVE "${CMAKE_SOURCE_DIR}" CONFIGURE_DEPENDS "${CMAKE_SOURCE_DIR}/cl/*.h" "${CMAKE_SOURCE_DIR}/cl/*.cl")
list(REMOVE_ITEM cl_headers "cl/prelude_opencl.h")
set(header_check_sources)
foreach(h IN LISTS cl_headers)
  string(REPLACE "/" "_" stem "${h}")
  set(tu "${CMAKE_BINARY_DIR}/header_check/${stem}.cpp")
  set(text "#include \"host/common/prelude_cpp.h\"\n#include \"${h}\"\n")
  if(EXISTS "${tu}")
    file(READ "${tu}" old_text)
  else()
    set(old_text "")
  endif()
  if(NOT old_text STREQUAL text)
    file(WRITE "${tu}" "${text}")
  endif()
  list(APPEND header_check_sources "${tu}")
endforeach()
add_library(cl_header_check OBJECT ${header_check_sources})
target_include_directories(cl_header_check PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/host)
target_compile_options(cl_header_check PRIVATE -O0 -Wundef -Werror=undef -Wno-unused-function)

file(GLOB cli_sources CONFIGURE_DEPENDS host/cli/*.cpp)
add_library(caustic_cli OBJECT ${cli_sources})
target_link_libraries(caustic_cli PUBLIC caustic_core CLI11::CLI11)
# caustic links no MPI, so it starts where MPI is not installed; its --mpi runs caustic-mpi
add_executable(caustic $<TARGET_OBJECTS:caustic_cli> host/mpi/mpi_forward.cpp)
target_link_libraries(caustic PRIVATE caustic_core CLI11::CLI11)

# ---- caustic-mpi: `mpirun -n N caustic render SCENE --mpi` (host/mpi/), where Open MPI is installed
set(caustic_have_mpi OFF)
if(NOT CAUSTIC_MPI STREQUAL "OFF")
  find_package(MPI QUIET COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(caustic_have_mpi ON)
  elseif(CAUSTIC_MPI STREQUAL "ON")
    message(FATAL_ERROR "CAUSTIC_MPI=ON but MPI was not found (libopenmpi-dev, openmpi-bin)")
  endif()
endif()
if(caustic_have_mpi)
  add_executable(caustic-mpi $<TARGET_OBJECTS:caustic_cli> host/mpi/mpi_render.cpp)
  target_link_libraries(caustic-mpi PRIVATE caustic_core CLI11::CLI11 MPI::MPI_CXX)
endif()
message(STATUS "caustic: MPI renders (caustic-mpi) ${caustic_have_mpi}")

# ---- preview window
set(caustic_have_gui OFF)
if(NOT CAUSTIC_GUI STREQUAL "OFF")
  pkg_check_modules(GLFW3 QUIET glfw3)
  pkg_check_modules(EPOXY QUIET epoxy)
  if(GLFW3_FOUND AND EPOXY_FOUND AND EXISTS "${CMAKE_SOURCE_DIR}/host/gui/main.cpp")
    set(caustic_have_gui ON)
  elseif(CAUSTIC_GUI STREQUAL "ON")
    message(FATAL_ERROR "CAUSTIC_GUI=ON but GLFW (libglfw3-dev) or libepoxy (libepoxy-dev) was not found")
  endif()
endif()
if(caustic_have_gui)
  file(GLOB gui_sources CONFIGURE_DEPENDS host/gui/*.cpp)
  add_executable(caustic-view ${gui_sources})
  target_include_directories(caustic-view PRIVATE ${GLFW3_INCLUDE_DIRS} ${EPOXY_INCLUDE_DIRS})
  target_link_libraries(caustic-view PRIVATE caustic_core ${GLFW3_LIBRARIES} ${EPOXY_LIBRARIES})
endif()
message(STATUS "caustic: preview window (caustic-view) ${caustic_have_gui}")

# ---- cmake --install: the programs, the shipped scenes and the documentation
include(GNUInstallDirs)
install(TARGETS caustic RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET caustic-mpi)
  install(TARGETS caustic-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
if(TARGET caustic-view)
  install(TARGETS caustic-view RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(DIRECTORY scenes/ DESTINATION ${CMAKE_INSTALL_DATADIR}/caustic/scenes)
install(DIRECTORY docs DESTINATION ${CMAKE_INSTALL_DOCDIR})  # docs/...: the README's links hold
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})

if(CAUSTIC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(CAUSTIC_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
