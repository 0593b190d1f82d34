# Helpers shared by every folder's CMakeLists.

# gs_warnings(target): the project's warning set, as errors, for our own code only.
# NOTE: GCC 12 reports false -Wrestrict warnings inside libstdc++ at -O2 for `"literal" +
# std::string` and for assigning a literal to a std::string (GCC bug 105329). They are errors
# like every other warning; the code avoids the two forms where GCC 12 flags them (e.g.
# std::string("m") + s, or building the string instead of assigning the literal).
function(gs_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endfunction()

# gs_library(name SOURCES ... [DEPS ...]): a static library gs_<name> with the alias gs::<name>.
# Headers are included by folder from the project root: #include "proto/sexp.hpp".
function(gs_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(gs_${name} STATIC ${ARG_SOURCES})
  add_library(gs::${name} ALIAS gs_${name})
  target_include_directories(gs_${name} PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}/generated)
  target_compile_features(gs_${name} PUBLIC cxx_std_20)
  target_link_libraries(gs_${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  gs_warnings(gs_${name})
endfunction()

# gs_executable(name SOURCES ... DEPS ...): one of the project's programs.
function(gs_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  gs_warnings(${name})
endfunction()

# gs_add_test(name SOURCES ... DEPS ... [LABELS ...]): a Catch2 test program tests/<lib>/<name>,
# registered test case by test case with CTest. Cases tagged [long] run only with GS_LONG_TESTS.
function(gs_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE gs_catch_main ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE GS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  gs_warnings(${name})
  # NOTE: CTest splits a discovered name at ';' and the case then never runs: refuse such names
  foreach(src IN LISTS ARG_SOURCES)
    file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/${src} bad REGEX "TEST_CASE\\(\"[^\"]*\\;")
    if(bad)
      message(FATAL_ERROR "${src}: a test name holds ';', which CTest cannot run: ${bad}")
    endif()
  endforeach()
  catch_discover_tests(${name} TEST_SPEC "~[long]" PROPERTIES LABELS "${ARG_LABELS}")
  if(GS_LONG_TESTS)
    catch_discover_tests(${name} TEST_SPEC "[long]" TEST_PREFIX "long:" PROPERTIES LABELS "long")
  endif()
endfunction()

# gs_embed_text(file symbol out_cpp): compiles a text file into the program as
# `extern const char* const <symbol>`, so that installed binaries need no data directory.
function(gs_embed_text file symbol out_cpp)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${file})
  file(READ ${file} content)
  set(delim "gsembed")
  file(WRITE ${out_cpp}.tmp "// generated from ${file} by gs_embed_text; do not edit\n"
       "namespace gs::embedded {\nextern const char* const ${symbol};\n"
       "const char* const ${symbol} = R\"${delim}(${content})${delim}\";\n}\n")
  file(COPY_FILE ${out_cpp}.tmp ${out_cpp} ONLY_IF_DIFFERENT)
endfunction()
