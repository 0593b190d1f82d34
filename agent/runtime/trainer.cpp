#include "agent/runtime/trainer.hpp"

namespace gs::agent {

Trainer::Trainer(const std::string& host, unsigned short port, std::chrono::milliseconds timeout)
    : client_(host, port, timeout) {}

void Trainer::send(const std::vector<proto::TrainerCommand>& commands) {
  client_.send(proto::format_trainer_commands(commands), std::chrono::seconds(2));
}

int Trainer::drain() {
  int n = 0;
  while (client_.try_receive(std::chrono::milliseconds(0))) ++n;
  return n;
}

}  // namespace gs::agent
