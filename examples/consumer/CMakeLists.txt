# A project that uses an installed trifuse, as a user's vehicle software would:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<trifuse prefix>
cmake_minimum_required(VERSION 3.20)
project(trifuse_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(trifuse 0.1 CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE trifuse::core trifuse::sim trifuse::data)
