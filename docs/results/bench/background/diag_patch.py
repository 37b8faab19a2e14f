# The diagnostic timestamps behind decomposition.txt and
# decomposition-turns.txt. Run from the repository root with
# /usr/bin/python3 on 8fa8677 (the search on the RPC thread) or on b0c4bc2
# and later (searches in turns); rebuild pomcpe-server and pomcpe-load, run
# pomcpe-load with stderr to c_TAG.txt and the server's stderr to s_TAG.txt,
# then join.py TAG. Not for committing:
# `git checkout server/service.cc bench/load_main.cc`.
STAMP = 'std::chrono::steady_clock::now().time_since_epoch().count()'


def patch(path, edits):
    s = open(path).read()
    for old, new in edits:
        assert old in s, f'{path}: not found:\n{old}'
        s = s.replace(old, new)
    open(path, 'w').write(s)


service = open('server/service.cc').read()
# The statement that runs the search, in either version of the code.
search = next(a for a in (
    '  absl::StatusOr<PlanResult> result = Search(*s.planner, *budget, context, &core);\n',
    '  budget->should_stop = StopOrYield(context, &core);\n'
    '  absl::StatusOr<PlanResult> result = s.planner->Plan(*budget);\n') if a in service)
answered = '''  response->set_final(true);
  s.last_used = absl::Now();
  return log.Done(grpc::Status::OK);
}

grpc::Status PlannerService::PlanStream('''
patch('server/service.cc', [
    ('''  const absl::Time arrived = absl::Now();
''', f'''  const absl::Time arrived = absl::Now();
  const int64_t d0 = {STAMP};
'''),
    (search, f'  const int64_t d1 = {STAMP};\n' + search + f'  const int64_t d2 = {STAMP};\n'),
    (answered, answered.replace('  return log.Done', f'''  const int64_t d3 = {STAMP};
  std::fprintf(stderr, "SDIAG %s %lld %lld %lld %lld\\n", request->session_id().c_str(),
               (long long)d0, (long long)d1, (long long)d2, (long long)d3);
  return log.Done''', 1)),
])
patch('bench/load_main.cc', [(
    '''    const double wall_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - sent).count();''',
    '''    const Clock::time_point received = Clock::now();
    const double wall_ms =
        std::chrono::duration<double, std::milli>(received - sent).count();
    std::fprintf(stderr, "CDIAG %s %d %lld %lld %d\\n", id.c_str(), first_plan ? 1 : 0,
                 (long long)sent.time_since_epoch().count(),
                 (long long)received.time_since_epoch().count(), round);''')])
