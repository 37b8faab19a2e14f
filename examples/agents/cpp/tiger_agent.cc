// Copyright 2026 The pomcpe Authors.
//
// Plays the Tiger problem against a running pomcpe-server: the agent keeps
// its own world (the tiger behind the left or the right door, a listen
// heard right 85 % of the time, a door opened and the tiger placed anew),
// asks the server for each action, acts, and reports what it heard by
// name. Prints each episode's return and the doors that found the gold.
//
//   tiger_agent --server=127.0.0.1:50051 [--episodes=3] [--steps=20] [--sims=2000]

#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>

#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/time/time.h"
#include "pomcpe/client/connection.h"
#include "pomcpe/client/session.h"

namespace {

// The value of --NAME=VALUE in argv, or `fallback`.
std::string Flag(int argc, char** argv, const std::string& name, const std::string& fallback) {
  const std::string prefix = "--" + name + "=";
  for (int i = 1; i < argc; ++i) {
    if (absl::StartsWith(argv[i], prefix)) return std::string(argv[i]).substr(prefix.size());
  }
  return fallback;
}

int Number(int argc, char** argv, const std::string& name, int fallback) {
  int value = fallback;
  if (!absl::SimpleAtoi(Flag(argc, argv, name, std::to_string(fallback)), &value) || value < 1) {
    std::cerr << "tiger_agent: --" << name << " must be a positive number\n";
    std::exit(2);
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  pomcpe::ConnectionOptions options;
  options.address = Flag(argc, argv, "server", "127.0.0.1:50051");
  const int episodes = Number(argc, argv, "episodes", 3);
  const int steps = Number(argc, argv, "steps", 20);
  const int sims = Number(argc, argv, "sims", 2000);
  absl::StatusOr<std::unique_ptr<pomcpe::Connection>> connection =
      pomcpe::Connection::Open(options);
  if (!connection.ok()) {
    std::cerr << "tiger_agent: " << connection.status() << "\n";
    return 1;
  }
  std::mt19937_64 world(7);
  std::bernoulli_distribution heard_right(0.85), left_door(0.5);
  int gold = 0, tigers = 0;
  for (int episode = 0; episode < episodes; ++episode) {
    pomcpe::v1::CreateSessionRequest request;
    request.set_domain("tiger");
    request.mutable_planner()->set_seed(episode + 1);
    absl::StatusOr<pomcpe::RemoteSession> session =
        pomcpe::RemoteSession::Create(**connection, request);
    if (!session.ok()) {
      std::cerr << "tiger_agent: " << session.status() << "\n";
      return 1;
    }
    bool tiger_left = left_door(world);
    double total = 0;
    for (int step = 0; step < steps; ++step) {
      absl::StatusOr<pomcpe::v1::PlanResponse> plan = session->Plan(absl::ZeroDuration(), sims);
      if (!plan.ok()) {
        std::cerr << "tiger_agent: " << plan.status() << "\n";
        return 1;
      }
      const std::string action = plan->best_action_name();
      std::string heard;
      if (action == "listen") {
        total -= 1;
        const bool right = heard_right(world);
        heard = (tiger_left == right) ? "tiger_left" : "tiger_right";
      } else {
        const bool opened_left = action == "open_left";
        const bool found_tiger = opened_left == tiger_left;
        total += found_tiger ? -100 : 10;
        (found_tiger ? tigers : gold) += 1;
        tiger_left = left_door(world);
        // After a door the observation carries nothing: either name will do.
        heard = "tiger_left";
      }
      absl::StatusOr<pomcpe::v1::AdvanceResponse> advanced = session->Advance(action, heard);
      if (!advanced.ok()) {
        std::cerr << "tiger_agent: " << advanced.status() << "\n";
        return 1;
      }
    }
    std::cout << "episode " << episode << ": return " << total << " in " << session->steps()
              << " steps\n";
    if (absl::Status deleted = session->Delete(); !deleted.ok()) {
      std::cerr << "tiger_agent: " << deleted << "\n";
      return 1;
    }
  }
  std::cout << "doors: " << gold << " gold, " << tigers << " tiger\n";
  return 0;
}
