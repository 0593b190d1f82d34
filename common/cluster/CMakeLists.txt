# common/cluster: what master, swap and client share about the cluster (the wire form of the swarm
# parameters, the token) and the client loop of Algorithm 3 (gs::cluster_client).
gs_library(cluster SOURCES messaging.cpp peers.cpp fixed_cost.cpp sense.cpp DEPS gs::proto gs::swarm gs::net spdlog::spdlog PRIVATE_DEPS nlohmann_json::nlohmann_json)
gs_library(cluster_client SOURCES client.cpp DEPS gs::cluster gs::log PRIVATE_DEPS nlohmann_json::nlohmann_json)
