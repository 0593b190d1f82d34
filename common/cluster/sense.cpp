#include "common/cluster/sense.hpp"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace gs::cluster {

Sense sense_of(const proto::Params& params) {
  if (params.objective != "command") return sense_of(params.objective);
  const auto config = nlohmann::json::parse(params.objective_config, nullptr, false);
  const nlohmann::json sense =
      config.is_object() && config.contains("sense") ? config["sense"] : nlohmann::json("maximised");
  if (sense == "maximised") return Sense{"fitness", true};
  if (sense == "minimised") return Sense{"fitness", false};
  throw std::invalid_argument("objective_config.sense must be \"maximised\" or \"minimised\", not " + sense.dump());
}

}  // namespace gs::cluster
