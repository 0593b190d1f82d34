#include "agent/runtime/session.hpp"

#include <stdexcept>

namespace gs::agent::runtime {
namespace {

const SessionOptions& validated(const SessionOptions& options) {
  options.validate();
  return options;
}

}  // namespace

void SessionOptions::validate() const {
  if (robot_type < 0 || robot_type > 4)
    throw std::invalid_argument("robot type " + std::to_string(robot_type) + " is not one of 0..4");
  if (unum < 0 || unum > 11) throw std::invalid_argument("unum " + std::to_string(unum) + " is not in 0..11");
  if (team.empty() || team.find_first_of("() \t\n") != std::string::npos)
    throw std::invalid_argument("team name '" + team + "' must be one word without parentheses");
  if (port == 0) throw std::invalid_argument("port 0 is not a server port");
}

AgentSession::AgentSession(const SessionOptions& options)
    : options_(validated(options)),
      type_(model::nao_models().type(options.robot_type)),
      client_(options.host, options.port, options.connect_timeout),
      estimator_(type_) {
  // scene: type 0 is the plain NAO, the others the heterogeneous one
  proto::SceneCommand scene;
  if (options_.robot_type == 0) {
    scene.rsg_path = "rsg/agent/nao/nao.rsg";
  } else {
    scene.rsg_path = "rsg/agent/nao/nao_hetero.rsg";
    scene.robot_type = options_.robot_type;
  }
  client_.send(proto::format_commands({scene}), options_.connect_timeout);
  receive(options_.first_perception_timeout);

  // init, then the first perception that carries our number and side
  std::vector<proto::Command> init{proto::InitCommand{options_.unum, options_.team}};
  if (options_.sync) init.emplace_back(proto::SynCommand{});
  client_.send(proto::format_commands(init), options_.cycle_timeout);
  receive(options_.first_perception_timeout);
  // NOTE: rcssserver3d takes the init like an effector: the number shows in the perception two
  // cycles after it. In sync mode each of those cycles needs our (syn); in real time the server
  // goes on by itself
  const auto deadline = std::chrono::steady_clock::now() + options_.first_perception_timeout;
  while (!estimator_.state().unum && std::chrono::steady_clock::now() < deadline) {
    if (options_.sync) client_.send(proto::format_commands({proto::SynCommand{}}), options_.cycle_timeout);
    receive(options_.cycle_timeout);
  }
}

void AgentSession::receive(std::chrono::milliseconds timeout) {
  const std::string text = client_.receive(timeout);
  if (auto err = proto::parse_perception_into(text, perception_, scratch_))
    throw std::runtime_error("perception from " + client_.address() + " does not parse: " + err->message());
  if (!perception_.skipped.empty()) {
    if (skipped_ == 0) first_skipped_ = perception_.skipped.front().message();
    skipped_ += static_cast<long>(perception_.skipped.size());
  }
  estimator_.update(perception_);
  ++cycles_;
}

void AgentSession::step(const std::vector<proto::Command>& commands) {
  out_.clear();
  for (const auto& c : commands) proto::format_command(c, out_);
  finish_cycle();
}

void AgentSession::step(const std::vector<proto::HingeCommand>& hinges) {
  out_.clear();
  for (const auto& h : hinges) proto::format_command(h, out_);
  finish_cycle();
}

void AgentSession::finish_cycle() {
  if (options_.sync) proto::format_command(proto::SynCommand{}, out_);
  client_.send(out_, options_.cycle_timeout);
  receive(options_.cycle_timeout);
}

}  // namespace gs::agent::runtime
