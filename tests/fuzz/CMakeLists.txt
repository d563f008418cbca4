# libFuzzer targets (clang only): configure a separate build with
#   cmake -S . -B build-fuzz -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DCAUSTIC_FUZZ=ON \
#         -DCAUSTIC_CUDA=OFF -DCAUSTIC_GUI=OFF -DCAUSTIC_TESTS=OFF
# (scripts/fuzz.sh does this and runs one target for a bounded time).
file(GLOB loader_sources ${CMAKE_SOURCE_DIR}/host/scene/*.cpp)
foreach(kind xml obj ply serialized)
  add_executable(fuzz_${kind} fuzz_scene.cpp ${loader_sources})
  target_include_directories(fuzz_${kind} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/host ${GLM_INCLUDE_DIR})
  target_compile_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer,address,undefined -g -O1)
  target_link_options(fuzz_${kind} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_${kind} PRIVATE pugixml::pugixml tinyobjloader::tinyobjloader ZLIB::ZLIB)
endforeach()
target_compile_definitions(fuzz_obj PRIVATE CAUSTIC_FUZZ_OBJ=1)
target_compile_definitions(fuzz_ply PRIVATE CAUSTIC_FUZZ_PLY=1)
target_compile_definitions(fuzz_serialized PRIVATE CAUSTIC_FUZZ_SERIALIZED=1)
