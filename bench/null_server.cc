// Copyright 2026 The pomcpe Authors.
//
// A control for the deadline measurements (docs/decisions/0004), not part of
// pomcpe's service: pomcpe-null-server, a Planner
// service that does no planning. Plan sleeps until its budget has passed
// since the request arrived and answers action 0; the other calls answer at
// once. NULL_BUSY=k runs k threads spinning at SCHED_IDLE (the searches'
// class) for the whole run, so the cores are as busy as under searches.
// pomcpe-load against it measures what gRPC, the scheduler and the load
// generator alone add to a 50 ms Plan, on the machine it runs on.
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include "grpcpp/grpcpp.h"
#include "pomcpe/v1/planner_service.grpc.pb.h"

namespace v1 = ::pomcpe::v1;

class NullPlanner final : public v1::Planner::Service {
  grpc::Status CreateSession(grpc::ServerContext*, const v1::CreateSessionRequest*,
                             v1::Session* out) override {
    out->set_session_id(std::to_string(next_++));
    out->set_session_token("t");
    return grpc::Status::OK;
  }
  grpc::Status Plan(grpc::ServerContext*, const v1::PlanRequest* request,
                    v1::PlanResponse* out) override {
    const auto arrived = std::chrono::steady_clock::now();
    const auto budget = std::chrono::seconds(request->time_budget().seconds()) +
                        std::chrono::nanoseconds(request->time_budget().nanos());
    std::this_thread::sleep_until(arrived + budget);
    out->set_best_action(0);
    out->set_simulations(1);
    const auto elapsed = std::chrono::steady_clock::now() - arrived;
    const int64_t ns = std::chrono::duration_cast<std::chrono::nanoseconds>(elapsed).count();
    out->mutable_elapsed()->set_seconds(ns / 1000000000);
    out->mutable_elapsed()->set_nanos(static_cast<int32_t>(ns % 1000000000));
    out->set_final(true);
    return grpc::Status::OK;
  }
  grpc::Status Advance(grpc::ServerContext*, const v1::AdvanceRequest*,
                       v1::AdvanceResponse*) override {
    return grpc::Status::OK;
  }
  grpc::Status DeleteSession(grpc::ServerContext*, const v1::DeleteSessionRequest*,
                             v1::DeleteSessionResponse*) override {
    return grpc::Status::OK;
  }
  std::atomic<int64_t> next_{1};
};

volatile std::sig_atomic_t g_stop = 0;

int main() {
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  std::atomic<bool> spin{true};
  std::vector<std::thread> busy;
  const int k = std::getenv("NULL_BUSY") ? std::atoi(std::getenv("NULL_BUSY")) : 0;
  for (int i = 0; i < k; ++i) {
    busy.emplace_back([&] {
      sched_param p{};
      pthread_setschedparam(pthread_self(), SCHED_IDLE, &p);
      volatile uint64_t x = 0;
      while (spin.load(std::memory_order_relaxed)) x = x + 1;
    });
  }
  NullPlanner service;
  grpc::ServerBuilder builder;
  int port = 0;
  builder.AddListeningPort("127.0.0.1:0", grpc::InsecureServerCredentials(), &port);
  builder.RegisterService(&service);
  auto server = builder.BuildAndStart();
  std::cout << "listening on 127.0.0.1:" << port << std::endl;
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  server->Shutdown(std::chrono::system_clock::now() + std::chrono::seconds(1));
  spin = false;
  for (auto& t : busy) t.join();
  return 0;
}
