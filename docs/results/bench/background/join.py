import sys, collections
def pct(v,q):
    v=sorted(v); 
    if not v: return float('nan')
    i=min(len(v)-1,int(q*len(v))); return v[i]
for tag in sys.argv[1:]:
    S=collections.defaultdict(list); C=collections.defaultdict(list)
    for l in open(f's_{tag}.txt'):
        if l.startswith('SDIAG'):
            _,i,a,b,c,d=l.split(); S[i].append(tuple(map(int,(a,b,c,d))))
    for l in open(f'c_{tag}.txt'):
        if l.startswith('CDIAG'):
            _,i,f,a,b=l.split(); C[i].append((int(f),int(a),int(b)))
    rows=[]
    for i in C:
        for (f,sent,recv),(d0,d1,d2,d3) in zip(C[i],S[i]):
            rows.append(dict(first=f, over=(recv-sent)/1e6-50, inb=(d0-sent)/1e6, wait=(d1-d0)/1e6,
              late=(d2-d0)/1e6-50, fill=(d3-d2)/1e6, out=(recv-d3)/1e6))
    print(tag, len(rows))
    for sel,name in ((lambda r:True,'all'),(lambda r:r['first']==1,'first'),(lambda r:r['first']==0,'later')):
        rs=[r for r in rows if sel(r)]
        print(' ',name,len(rs),' '.join(f"{k}: p50 {pct([r[k] for r in rs],.5):.2f} p99 {pct([r[k] for r in rs],.99):.2f}" for k in ('over','inb','late','fill','out')))
    # worst 2% by overshoot: mean of components
    rs=sorted(rows,key=lambda r:-r['over'])[:max(1,len(rows)//50)]
    print('  worst2%', ' '.join(f"{k} {sum(r[k] for r in rs)/len(rs):.2f}" for k in ('over','inb','late','fill','out')), 'first', sum(r['first'] for r in rs))
