# libFuzzer targets (configure with CC=clang CXX=clang++ -DGS_FUZZ=ON; scripts/bench/fuzz.sh does it).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GS_FUZZ needs clang for libFuzzer: configure with CC=clang CXX=clang++")
endif()

foreach(name sexp_fuzz frame_fuzz)
  add_executable(gs-${name} ${name}.cpp)
  target_link_libraries(gs-${name} PRIVATE gs::proto)
  target_compile_options(gs-${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
  target_link_options(gs-${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  gs_warnings(gs-${name})
endforeach()
