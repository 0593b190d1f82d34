# One Catch2 main for every test program; each tests/<lib>/ mirrors a library.
add_library(gs_catch_main STATIC catch_main.cpp)
target_link_libraries(gs_catch_main PUBLIC Catch2::Catch2)

foreach(folder IN ITEMS common proto sim_server agent swap master view)
  if(folder IN_LIST GS_FOLDERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/CMakeLists.txt)
    add_subdirectory(${folder})
  endif()
endforeach()
# scripts/experiments/experiment.sh end to end (needs the cluster's programs)
if("master" IN_LIST GS_FOLDERS AND "agent" IN_LIST GS_FOLDERS AND "sim_server" IN_LIST GS_FOLDERS AND "swap" IN_LIST GS_FOLDERS)
  add_subdirectory(exp)
endif()
