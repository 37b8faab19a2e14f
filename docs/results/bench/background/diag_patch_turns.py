# The diagnostic timestamps of decomposition.txt, for the code from b0c4bc2
# on (searches in turns). Run from the repository root with /usr/bin/python3,
# rebuild pomcpe-server and pomcpe-load, run pomcpe-load with stderr to
# c_TAG.txt and the server's stderr to s_TAG.txt, then join.py TAG.
# Not for committing: `git checkout server/service.cc bench/load_main.cc`.
p = 'server/service.cc'
s = open(p).read()
a = '''  const absl::Time arrived = absl::Now();
  RpcLog log(limits_.verbosity, "Plan", request->session_id());'''
assert a in s
s = s.replace(a, '''  const absl::Time arrived = absl::Now();
  const int64_t d0 = std::chrono::steady_clock::now().time_since_epoch().count();
  RpcLog log(limits_.verbosity, "Plan", request->session_id());''')
a = '''  absl::StatusOr<PlanResult> result = Search(*s.planner, *budget, context, &core);
  if (!result.ok()) return log.Done(ToGrpc(result.status()));
  FillPlan(*s.model, *result, response);
  response->set_final(true);
  s.last_used = absl::Now();'''
assert a in s
s = s.replace(a, '''  const int64_t d1 = std::chrono::steady_clock::now().time_since_epoch().count();
  absl::StatusOr<PlanResult> result = Search(*s.planner, *budget, context, &core);
  const int64_t d2 = std::chrono::steady_clock::now().time_since_epoch().count();
  if (!result.ok()) return log.Done(ToGrpc(result.status()));
  FillPlan(*s.model, *result, response);
  response->set_final(true);
  s.last_used = absl::Now();
  const int64_t d3 = std::chrono::steady_clock::now().time_since_epoch().count();
  std::fprintf(stderr, "SDIAG %s %lld %lld %lld %lld\\n", request->session_id().c_str(),
               (long long)d0, (long long)d1, (long long)d2, (long long)d3);''')
open(p, 'w').write(s)
p = 'bench/load_main.cc'
s = open(p).read()
a = '''    const double wall_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - sent).count();'''
assert a in s
s = s.replace(a, '''    const Clock::time_point received = Clock::now();
    const double wall_ms =
        std::chrono::duration<double, std::milli>(received - sent).count();
    std::fprintf(stderr, "CDIAG %s %d %lld %lld %d\\n", id.c_str(), first_plan ? 1 : 0,
                 (long long)sent.time_since_epoch().count(),
                 (long long)received.time_since_epoch().count(), round);''')
open(p, 'w').write(s)
