# tests of the game around the physics (sim_server/game/), one file per component
foreach(part IN ITEMS play_mode teams say trainer game)
  gs_add_test(sim_game_${part}_test SOURCES ${part}_test.cpp DEPS gs::sim_game LABELS unit)
endforeach()
