#include "agent/runtime/trainer.hpp"

namespace gs::agent::runtime {

Trainer::Trainer(const std::string& host, unsigned short port, std::chrono::milliseconds timeout)
    : client_(host, port, timeout) {
  // the first message carries every header setting
  if (auto first = client_.try_receive(timeout)) {
    if (auto m = proto::parse_monitor_message(*first); m.ok())
      supports_reset_ = m.value().header.setting("TrainerReset") == 1.0;
  }
}

void Trainer::send(const std::vector<proto::TrainerCommand>& commands) {
  client_.send(proto::format_trainer_commands(commands), std::chrono::seconds(2));
}

int Trainer::drain() {
  int n = 0;
  while (client_.try_receive(std::chrono::milliseconds(0))) ++n;
  return n;
}

}  // namespace gs::agent::runtime
