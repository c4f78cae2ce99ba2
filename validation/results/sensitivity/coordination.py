import sys, math
from collections import defaultdict
def load(p):
    L=open(p).read().splitlines(); i=[k for k,l in enumerate(L) if l.startswith('Atoms')][0]
    rows=[]
    for l in L[i+1:]:
        if not l.strip():
            if rows: break
            continue
        if l[0].isalpha(): break
        rows.append([float(x) for x in l.split()[:7]])
    return rows
for p in sys.argv[1:]:
    a=load(p); n=len(a); cell=1.1e-3; g=defaultdict(list)
    for k,r in enumerate(a): g[tuple(int(math.floor(v/cell)) for v in r[4:7])].append(k)
    c=[0]*n; ovs=[]
    for k,r in enumerate(a):
        ci=tuple(int(math.floor(v/cell)) for v in r[4:7])
        for dx in (-1,0,1):
            for dy in (-1,0,1):
                for dz in (-1,0,1):
                    for j in g.get((ci[0]+dx,ci[1]+dy,ci[2]+dz),()):
                        if j<=k: continue
                        s=a[j]; D=math.dist(r[4:7],s[4:7]); R=(r[2]+s[2])/2
                        if D<R: c[k]+=1; c[j]+=1; ovs.append((R-D)/R)
    top=max(r[6]+r[2]/2 for r in a)
    print(f"{p.split('/')[-3:]}: n={n} top={top*1e3:.2f} mm mean coordination {sum(c)/n:.2f}, of spheres with >=2 contacts {sum(x for x in c if x>=2)/max(1,sum(1 for x in c if x>=2)):.2f} (c<2: {100*sum(1 for x in c if x<2)/n:.0f} %), mean overlap {100*sum(ovs)/max(1,len(ovs)):.3f} % of d")
