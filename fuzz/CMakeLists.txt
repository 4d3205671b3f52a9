# Fuzz targets, a project of their own because libFuzzer needs clang while the renderer is
# built with g++. They use only the readers' sources, none of the renderer's dependencies.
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

add_executable(ply_fuzz ply_fuzz.cpp ${PM_SRC}/io/ply_reader.cpp)
target_include_directories(ply_fuzz PRIVATE ${PM_SRC})
target_compile_options(ply_fuzz PRIVATE ${PM_FUZZ_FLAGS})
target_link_options(ply_fuzz PRIVATE ${PM_FUZZ_FLAGS})

# pbrt scene files: tokenizer, parameter lists, typed getters.
#   build-fuzz/pbrt_fuzz -dict=fuzz/pbrt.dict -max_len=2048 build-fuzz/corpus-pbrt fuzz/corpus/pbrt
add_executable(pbrt_fuzz pbrt_fuzz.cpp ${PM_SRC}/io/pbrt/tokenizer.cpp
               ${PM_SRC}/io/pbrt/parameters.cpp ${PM_SRC}/io/pbrt/spectrum.cpp)
target_include_directories(pbrt_fuzz PRIVATE ${PM_SRC})
target_compile_options(pbrt_fuzz PRIVATE ${PM_FUZZ_FLAGS})
target_link_options(pbrt_fuzz PRIVATE ${PM_FUZZ_FLAGS})

# JSON scene files through parseScene; OBJ/PLY paths resolve in scenes/.
#   build-fuzz/scene_json_fuzz -dict=fuzz/scene_json.dict -max_len=4096 build-fuzz/corpus-scene_json fuzz/corpus/scene_json
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyobjloader REQUIRED)
add_executable(scene_json_fuzz scene_json_fuzz.cpp ${PM_SRC}/io/scene_json.cpp
               ${PM_SRC}/io/json_locations.cpp ${PM_SRC}/io/json_reader.cpp
               ${PM_SRC}/io/obj_loader.cpp ${PM_SRC}/io/ply_reader.cpp
               ${PM_SRC}/scene/light.cpp ${PM_SRC}/scene/material.cpp ${PM_SRC}/scene/shape.cpp
               ${PM_SRC}/scene/camera.cpp)
target_include_directories(scene_json_fuzz PRIVATE ${PM_SRC})
target_compile_definitions(scene_json_fuzz PRIVATE
                           PM_FUZZ_SCENE_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../scenes")
target_link_libraries(scene_json_fuzz PRIVATE nlohmann_json::nlohmann_json
                      tinyobjloader::tinyobjloader)
target_compile_options(scene_json_fuzz PRIVATE ${PM_FUZZ_FLAGS})
target_link_options(scene_json_fuzz PRIVATE ${PM_FUZZ_FLAGS})

# OBJ/MTL through loadObj; the input is split at its first NUL into fuzz.obj and fuzz.mtl.
#   build-fuzz/obj_fuzz -dict=fuzz/obj.dict -max_len=4096 build-fuzz/corpus-obj fuzz/corpus/obj
add_executable(obj_fuzz obj_fuzz.cpp ${PM_SRC}/io/obj_loader.cpp ${PM_SRC}/scene/material.cpp
               ${PM_SRC}/scene/shape.cpp)
target_include_directories(obj_fuzz PRIVATE ${PM_SRC})
target_link_libraries(obj_fuzz PRIVATE tinyobjloader::tinyobjloader)
target_compile_options(obj_fuzz PRIVATE ${PM_FUZZ_FLAGS})
target_link_options(obj_fuzz PRIVATE ${PM_FUZZ_FLAGS})

# SPPM checkpoints through readCheckpoint; an odd first byte stamps the true size and CRC.
#   build-fuzz/checkpoint_fuzz -dict=fuzz/checkpoint.dict -max_len=4096 build-fuzz/corpus-checkpoint fuzz/corpus/checkpoint
add_executable(checkpoint_fuzz checkpoint_fuzz.cpp ${PM_SRC}/io/checkpoint.cpp
               ${PM_SRC}/io/atomic_file.cpp)
target_include_directories(checkpoint_fuzz PRIVATE ${PM_SRC})
target_compile_options(checkpoint_fuzz PRIVATE ${PM_FUZZ_FLAGS})
target_link_options(checkpoint_fuzz PRIVATE ${PM_FUZZ_FLAGS})

# The whole pbrt parser through parsePbrtScene; Include and plymesh paths resolve in
# tests/data/pbrt. Seeds and dictionary shared with pbrt_fuzz.
#   build-fuzz/pbrt_scene_fuzz -dict=fuzz/pbrt.dict -max_len=4096 build-fuzz/corpus-pbrt_scene fuzz/corpus/pbrt
file(GLOB PM_PBRT_SOURCES ${PM_SRC}/io/pbrt/*.cpp)
# (image_io: imagemap textures and pfm/exr environment maps.)
find_package(OpenEXR 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_executable(pbrt_scene_fuzz pbrt_scene_fuzz.cpp ${PM_PBRT_SOURCES} ${PM_SRC}/io/ply_reader.cpp
               ${PM_SRC}/io/image_io.cpp ${PM_SRC}/io/atomic_file.cpp
               ${PM_SRC}/scene/light.cpp ${PM_SRC}/scene/material.cpp ${PM_SRC}/scene/shape.cpp
               ${PM_SRC}/scene/camera.cpp)
target_link_libraries(pbrt_scene_fuzz PRIVATE OpenEXR::OpenEXR PkgConfig::STB)
target_include_directories(pbrt_scene_fuzz PRIVATE ${PM_SRC})
target_compile_definitions(pbrt_scene_fuzz PRIVATE
                           PM_FUZZ_PBRT_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../tests/data/pbrt")
target_compile_options(pbrt_scene_fuzz PRIVATE ${PM_FUZZ_FLAGS})
target_link_options(pbrt_scene_fuzz PRIVATE ${PM_FUZZ_FLAGS})
