# Fuzz targets, a project of their own because libFuzzer needs clang while the renderer is
# built with g++. The scene's modules (core, io, material, scene, texture) form one static
# library built with the fuzzer's instrumentation; a target links only the objects it reaches,
# so a source that moves between modules needs no change here.
#
#   cmake -S fuzz -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo
#   cmake --build build-fuzz
#   build-fuzz/ply_fuzz -dict=fuzz/ply.dict -max_len=4096 build-fuzz/corpus fuzz/corpus/ply
#
# (the first corpus directory collects new inputs; fuzz/corpus/ply holds the seeds).
cmake_minimum_required(VERSION 3.20)
project(photonmap_fuzz CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

set(PM_SRC ${CMAKE_CURRENT_SOURCE_DIR}/../src)
set(PM_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)

find_package(embree 3 REQUIRED)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

file(GLOB PM_FUZZED_SOURCES ${PM_SRC}/core/*.cpp ${PM_SRC}/io/*.cpp ${PM_SRC}/io/pbrt/*.cpp
     ${PM_SRC}/material/*.cpp ${PM_SRC}/scene/*.cpp ${PM_SRC}/texture/*.cpp)
add_library(pm_fuzzed STATIC ${PM_FUZZED_SOURCES})
target_include_directories(pm_fuzzed PUBLIC ${PM_SRC})
target_compile_options(pm_fuzzed PUBLIC -fsanitize=fuzzer-no-link,address,undefined
                       -fno-sanitize-recover=undefined)
target_link_libraries(pm_fuzzed PUBLIC embree TBB::tbb nlohmann_json::nlohmann_json
                      tinyobjloader::tinyobjloader OpenEXR::OpenEXR PkgConfig::STB)

# pm_fuzz(NAME): the target NAME_fuzz from NAME_fuzz.cpp.
function(pm_fuzz name)
    add_executable(${name}_fuzz ${name}_fuzz.cpp)
    target_link_libraries(${name}_fuzz PRIVATE pm_fuzzed)
    target_compile_options(${name}_fuzz PRIVATE ${PM_FUZZ_FLAGS})
    target_link_options(${name}_fuzz PRIVATE ${PM_FUZZ_FLAGS})
endfunction()

#   build-fuzz/ply_fuzz -dict=fuzz/ply.dict -max_len=4096 build-fuzz/corpus fuzz/corpus/ply
pm_fuzz(ply)
# pbrt scene files: tokenizer, parameter lists, typed getters.
#   build-fuzz/pbrt_fuzz -dict=fuzz/pbrt.dict -max_len=2048 build-fuzz/corpus-pbrt fuzz/corpus/pbrt
pm_fuzz(pbrt)
# JSON scene files through parseScene; OBJ/PLY paths resolve in scenes/.
#   build-fuzz/scene_json_fuzz -dict=fuzz/scene_json.dict -max_len=4096 build-fuzz/corpus-scene_json fuzz/corpus/scene_json
pm_fuzz(scene_json)
target_compile_definitions(scene_json_fuzz PRIVATE
                           PM_FUZZ_SCENE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../scenes")
# OBJ/MTL through loadObj; the input is split at its first NUL into fuzz.obj and fuzz.mtl.
#   build-fuzz/obj_fuzz -dict=fuzz/obj.dict -max_len=4096 build-fuzz/corpus-obj fuzz/corpus/obj
pm_fuzz(obj)
# SPPM checkpoints through readCheckpoint; an odd first byte stamps the true size and CRC.
#   build-fuzz/checkpoint_fuzz -dict=fuzz/checkpoint.dict -max_len=4096 build-fuzz/corpus-checkpoint fuzz/corpus/checkpoint
pm_fuzz(checkpoint)
# The whole pbrt parser through parsePbrtScene; Include and plymesh paths resolve in
# tests/data/pbrt. Seeds and dictionary shared with pbrt_fuzz.
#   build-fuzz/pbrt_scene_fuzz -dict=fuzz/pbrt.dict -max_len=4096 build-fuzz/corpus-pbrt_scene fuzz/corpus/pbrt
pm_fuzz(pbrt_scene)
target_compile_definitions(pbrt_scene_fuzz PRIVATE
                           PM_FUZZ_PBRT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../tests/data/pbrt")
