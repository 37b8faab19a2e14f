import re
p='server/service.cc'
s=open(p).read()
s=s.replace('''  const absl::Time arrived = absl::Now();
  RpcLog log(limits_.verbosity, "Plan", request->session_id());''','''  const absl::Time arrived = absl::Now();
  const int64_t d0 = std::chrono::steady_clock::now().time_since_epoch().count();
  RpcLog log(limits_.verbosity, "Plan", request->session_id());''')
s=s.replace('''  budget->should_stop = StopOrYield(context, &core);
  absl::StatusOr<PlanResult> result = s.planner->Plan(*budget);
  if (!result.ok()) return log.Done(ToGrpc(result.status()));
  FillPlan(*s.model, *result, response);
  response->set_final(true);
  s.last_used = absl::Now();''','''  const int64_t d1 = std::chrono::steady_clock::now().time_since_epoch().count();
  budget->should_stop = StopOrYield(context, &core);
  absl::StatusOr<PlanResult> result = s.planner->Plan(*budget);
  const int64_t d2 = std::chrono::steady_clock::now().time_since_epoch().count();
  if (!result.ok()) return log.Done(ToGrpc(result.status()));
  FillPlan(*s.model, *result, response);
  response->set_final(true);
  s.last_used = absl::Now();
  const int64_t d3 = std::chrono::steady_clock::now().time_since_epoch().count();
  std::fprintf(stderr, "SDIAG %s %lld %lld %lld %lld\\n", request->session_id().c_str(), (long long)d0, (long long)d1, (long long)d2, (long long)d3);''')
open(p,'w').write(s)
p='bench/load_main.cc'
s=open(p).read()
s=s.replace('''    const double wall_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - sent).count();''','''    const Clock::time_point received = Clock::now();
    const double wall_ms =
        std::chrono::duration<double, std::milli>(received - sent).count();
    std::fprintf(stderr, "CDIAG %s %d %lld %lld\\n", id.c_str(), first_plan ? 1 : 0, (long long)sent.time_since_epoch().count(), (long long)received.time_since_epoch().count());''')
open(p,'w').write(s)
