import sys, numpy as np, torch
torch.set_num_threads(1)
sys.argv=['x']
exec(open('data/vln2/train_vlm.py').read().split('if __name__')[0])
from sparkd.models.vlm import VlmReasoner
ctr, cho = split_contrast('data/vln2/contrast.npz')
sub = {k: v[:320] for k, v in ctr.items()}
for p in ['data/vln2/vlm_a','data/vln2/vlm_b']:
    print(p, 'train', pair_head_acc(VlmReasoner.load(p), sub))
# confusion on heldout
r=VlmReasoner.load('data/vln2/vlm_b')
from sparkd.train.vlm import VlmBatcher
import collections
b=VlmBatcher(cho, r.tokenizer, r.cfg)
frames,prompt,_=b.batch(np.arange(b.n), np.zeros(b.n,bool))
toks,_=r.model.greedy(frames,prompt,8,r.tokenizer.eos_id,r.tokenizer.pad_id)
c=collections.Counter()
for i,t in enumerate(toks):
    c[(str(cho['answer'][i]).split(' . ')[0], r.tokenizer.decode(t.tolist()).split(' . ')[0])]+=1
for k,v in sorted(c.items()): print(k,v)
