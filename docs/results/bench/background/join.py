# Joins the diagnostic timestamps (diag_patch.py):
# s_TAG.txt (the server's SDIAG lines) and c_TAG.txt (pomcpe-load's CDIAG
# lines), matched by session and order. Prints, in milliseconds, each Plan's
# overshoot and its parts: in (client send to handler entry), late (search
# end - entry - 50 ms), fill (building the answer), out (reply to client
# receipt); split by first / later Plans, and by round when the client
# lines carry it (the rounds of decomposition-turns.txt). /usr/bin/python3 join.py TAG...
import collections
import sys


def pct(v, q):
    v = sorted(v)
    return v[min(len(v) - 1, int(q * len(v)))] if v else float('nan')


def summary(name, rows, keys):
    parts = ' '.join(f"{k}: p50 {pct([r[k] for r in rows], .5):.2f} "
                     f"p99 {pct([r[k] for r in rows], .99):.2f}" for k in keys)
    print(' ', name, len(rows), parts)


for tag in sys.argv[1:]:
    server, client = collections.defaultdict(list), collections.defaultdict(list)
    for line in open(f's_{tag}.txt'):
        if line.startswith('SDIAG'):
            _, sid, *t = line.split()
            server[sid].append(tuple(map(int, t)))
    for line in open(f'c_{tag}.txt'):
        if line.startswith('CDIAG'):
            _, sid, *t = line.split()
            client[sid].append(tuple(map(int, t)) + ((-1,) if len(t) == 3 else ()))
    rows = []
    for sid, plans in client.items():
        for (first, sent, recv, rnd), (d0, d1, d2, d3) in zip(plans, server[sid]):
            rows.append(dict(first=first, rnd=rnd, over=(recv - sent) / 1e6 - 50,
                             inb=(d0 - sent) / 1e6, late=(d2 - d0) / 1e6 - 50,
                             fill=(d3 - d2) / 1e6, out=(recv - d3) / 1e6))
    print(tag, len(rows))
    keys = ('over', 'inb', 'late', 'fill', 'out')
    summary('all', rows, keys)
    if any(r['rnd'] >= 0 for r in rows):
        summary('round0', [r for r in rows if r['rnd'] == 0], keys)
        summary('first,later rounds', [r for r in rows if r['first'] and r['rnd'] > 0], keys)
    else:
        summary('first', [r for r in rows if r['first']], keys)
    summary('later', [r for r in rows if not r['first']], keys)
    worst = sorted(rows, key=lambda r: -r['over'])[:max(1, len(rows) // 50)]
    print('  worst2%', ' '.join(f"{k} {sum(r[k] for r in worst) / len(worst):.2f}" for k in keys),
          'first', sum(r['first'] for r in worst), 'rounds', [r['rnd'] for r in worst])
