import math, numpy as np, torch
torch.set_num_threads(1)
from sparkd.sim.episodes import make_episodes
from sparkd.sim.world import World
from sparkd.train.data import _line_of_sight, _bearing
specs = make_episodes("vln","val",60)
stats=[]
for spec in specs:
    w=World(spec); pose=w.pose
    objs=[(o,_bearing(pose,o.center)) for o in w.scene.objects]
    left=[x for x in objs if math.radians(30)<x[1]<math.radians(100)]
    right=[x for x in objs if -math.radians(100)<x[1]<-math.radians(30)]
    if not left or not right: continue
    row=[]
    for o,b in (left[0],right[0]):
        dist=float(o.distance_to(pose[:2]))
        stop=float(np.linalg.norm(o.center-pose[:2]))-dist+0.1
        vis = abs(b)<math.radians(45) and dist<5 and _line_of_sight(w.scene,pose[:2],np.asarray(o.center),stop)
        row.append((round(math.degrees(b)),round(dist,1),vis,o.label))
    stats.append(row)
for r in stats: print(r)
v=np.array([[x[2] for x in r] for r in stats])
print(len(stats), "both vis",v.all(1).sum(),"one",(v.sum(1)==1).sum(),"none",(~v.any(1)).sum())
inf=np.array([[abs(x[0])<45 for x in r] for r in stats]); print("in fov both",inf.all(1).sum(),"one",(inf.sum(1)==1).sum())
same=sum(r[0][3]==r[1][3] for r in stats); print("same label",same)
