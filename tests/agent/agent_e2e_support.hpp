// What the agent's e2e tests share: a session to the fixture's simulator, and the torso's
// position as the server knows it (the ground truth the agent's own figures are held to).
#pragma once
#include <Eigen/Core>

#include "agent/runtime/session.hpp"
#include "../support/sim_fixture.hpp"

namespace gs::testing {

inline agent::runtime::SessionOptions session_to(const SimFixture& sim) {
  agent::runtime::SessionOptions o;
  o.port = sim.agent_port();
  o.team = "Test";
  return o;
}

/// The torso (x, y) of the only robot.
inline Eigen::Vector2d server_torso(SimFixture& sim) {
  return sim.on_world([](const sim::physics::World& w) {
    const auto id = w.robots().at(0);
    return Eigen::Vector2d(w.body_state(id, 0).pos.head<2>());
  });
}

}  // namespace gs::testing
