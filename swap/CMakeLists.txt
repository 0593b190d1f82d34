# swap/: the swap program of PCLPSO (Algorithm 2 of the gait paper), one per swarm.
gs_library(swap SOURCES swap.cpp generations.cpp DEPS gs::cluster gs::net gs::files gs::swarm gs::swarm_pagmo gs::log)
gs_executable(gaitswarm-swap SOURCES main.cpp DEPS gs::swap Boost::program_options)
