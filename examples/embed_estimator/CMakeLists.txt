# Vehicle software embedding a trifuse estimator, built against an installed trifuse:
#   cmake -S examples/embed_estimator -B build-embed -DCMAKE_PREFIX_PATH=<trifuse prefix>
cmake_minimum_required(VERSION 3.20)
project(trifuse_embed_estimator LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(trifuse 0.1 CONFIG REQUIRED)

add_executable(embed_estimator main.cpp)
# trifuse::eval brings every built-in estimator type (geometry, fusion) through one registry.
target_link_libraries(embed_estimator PRIVATE trifuse::eval trifuse::data trifuse::core)
