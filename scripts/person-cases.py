#!/usr/bin/env python3
"""Each collision of a person-variant sweep, with what the robot was doing.

    target/release/avi sweep --file sweeps/person-held-out.json --export-variants DIR --jsonl ROWS
    python3 scripts/person-cases.py ROWS DIR

For every run with a collision: when the robot touched the person, the
person's speed, the robot's speed then, and the bearing of the person from
the robot's heading one second before (the paper's seven rays see from -90 to
+90 degrees). Re-runs each variant with `avi run --set beyond_paper=on`, as
the sweep file does.
"""
import json, subprocess, math, csv, os, sys, tempfile
if len(sys.argv) != 3:
    sys.exit(__doc__)
rows=[json.loads(l) for l in open(sys.argv[1])]
tmp=os.path.join(tempfile.mkdtemp(), 'telemetry.csv')
out=[]
for r in rows:
    if r['status']!='ok' or r['collisions']==0: continue
    v=r['variant']; c=r['controller']
    path=os.path.join(sys.argv[2], f'paper-sim2-person-{v}.json')
    sc=json.load(open(path)); d=sc['dynamic_obstacles'][0]
    res=subprocess.run(['target/release/avi','run',path,'--controller',c,'--set','beyond_paper=on','--csv',tmp,'--json'],capture_output=True,text=True)
    tel=list(csv.DictReader(open(tmp)))
    # disc position over time: straight route, start delay, speed
    (x0,y0),(x1,y1)=d['waypoints'][0],d['waypoints'][-1]
    L=math.hypot(x1-x0,y1-y0); ux,uy=(x1-x0)/L,(y1-y0)/L
    def disc(t):
        s=max(0.0,min(L,(t-d['start_delay_s'])*d['speed'])); return x0+ux*s,y0+uy*s
    best=(1e9,None)
    for row in tel:
        t=float(row['t']); px,py=float(row['x']),float(row['y']); dx,dy=disc(t)
        g=math.hypot(px-dx,py-dy)-d['radius']-0.105
        if g<best[0]: best=(g,row)
    hit=best[1]
    if best[0] > 0: out.append((v,c,f'closest to the disc {best[0]:.3f} m: the contact was with a wall')); continue
    t=float(hit['t']); th=float(hit['theta'])
    # where the disc came from, 1 s before contact, relative to the robot's heading
    row1=min(tel,key=lambda q: abs(float(q['t'])-(t-1.0)))
    px,py=float(row1['x']),float(row1['y']); dx,dy=disc(t-1.0)
    bearing=math.degrees(math.atan2(dy-py,dx-px)-float(row1['theta']))
    bearing=(bearing+180)%360-180
    out.append((v,c,f"t {t:.1f} s, disc {d['speed']:.2f} m/s, robot {float(hit['v']):.2f} m/s, bearing 1 s before {bearing:+.0f} deg"))
print('| variant | controller | what happened |')
print('|---|---|---|')
for o in out: print(f'| {o[0]} | {o[1]} | {o[2]} |')
