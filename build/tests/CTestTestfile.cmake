# CMake generated Testfile for 
# Source directory: /work/main/tests
# Build directory: /work/main/build/tests
# 
# This file includes the relevant testing commands required for 
# testing this directory and lists subdirectories to be tested as well.
add_test([=[install.consumer_builds_against_installed_package]=] "/usr/bin/cmake" "-DBUILD_DIR=/work/main/build" "-DSOURCE_DIR=/work/main" "-DWORK_DIR=/work/main/build/install-test" "-DGENERATOR=Ninja" "-DTRIFUSE_WITH_TORCH=ON" "-P" "/work/main/tests/install/consumer_test.cmake")
set_tests_properties([=[install.consumer_builds_against_installed_package]=] PROPERTIES  LABELS "install" TIMEOUT "900" _BACKTRACE_TRIPLES "/work/main/tests/CMakeLists.txt;9;add_test;/work/main/tests/CMakeLists.txt;0;")
