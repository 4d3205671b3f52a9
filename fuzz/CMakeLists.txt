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
