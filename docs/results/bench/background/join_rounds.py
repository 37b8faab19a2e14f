import sys, collections
def pct(v,q):
    v=sorted(v)
    if not v: return float('nan')
    return v[min(len(v)-1,int(q*len(v)))]
for tag in sys.argv[1:]:
    S=collections.defaultdict(list); C=collections.defaultdict(list)
    for l in open(f's_{tag}.txt'):
        if l.startswith('SDIAG'):
            _,i,a,b,c,d=l.split(); S[i].append(tuple(map(int,(a,b,c,d))))
    for l in open(f'c_{tag}.txt'):
        if l.startswith('CDIAG'):
            _,i,f,a,b,r=l.split(); C[i].append((int(f),int(a),int(b),int(r)))
    rows=[]
    for i in C:
        for (f,sent,recv,rnd),(d0,d1,d2,d3) in zip(C[i],S[i]):
            rows.append(dict(first=f, rnd=rnd, over=(recv-sent)/1e6-50, inb=(d0-sent)/1e6, wait=(d1-d0)/1e6,
              late=(d2-d0)/1e6-50, out=(recv-d3)/1e6))
    print(tag, len(rows))
    for name,sel in (('round0',lambda r:r['rnd']==0),('first,later rounds',lambda r:r['first']==1 and r['rnd']>0),('not first',lambda r:r['first']==0)):
        rs=[r for r in rows if sel(r)]
        print(' ',name,len(rs),' '.join(f"{k}: p50 {pct([r[k] for r in rs],.5):.2f} p99 {pct([r[k] for r in rs],.99):.2f} max {max([r[k] for r in rs] or [0]):.2f}" for k in ('over','inb','late','out')))
    rs=sorted(rows,key=lambda r:-r['over'])[:13]
    print('  worst13 rounds', [r['rnd'] for r in rs])
