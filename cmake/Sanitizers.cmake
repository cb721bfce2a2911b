# Sanitizer and fuzzing builds (docs/reliability.md).
#
# TRIFUSE_SANITIZE=ON instruments every target with AddressSanitizer and UndefinedBehaviorSanitizer;
# any UB report aborts, so a test that triggers one fails (`scripts/test.sh --sanitize`).
# TRIFUSE_BUILD_FUZZERS=ON (clang only) adds the libFuzzer targets of fuzz/ and implies the
# sanitizers (`scripts/fuzz.sh`).
option(TRIFUSE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TRIFUSE_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang)" OFF)

if(TRIFUSE_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "TRIFUSE_BUILD_FUZZERS needs clang (libFuzzer): CXX=clang++-14 CC=clang-14")
  endif()
  set(TRIFUSE_SANITIZE ON)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(TRIFUSE_SANITIZE)
  set(trifuse_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${trifuse_sanitize_flags})
  add_link_options(${trifuse_sanitize_flags})
  # Under ASan (__SANITIZE_ADDRESS__) Eigen switches to its handmade aligned allocator, while the
  # uninstrumented Debian libraries (PCL) keep malloc: a cloud resized inside libpcl and freed in
  # our code then reads outside its block. Keep Eigen's choice the libraries made (glibc's malloc
  # is 16-byte aligned on x86-64). See docs/reliability.md.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()
