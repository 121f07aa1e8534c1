"""Does the grey level inside the hand carry the fist letters across lighting?
(Issue #13, session 24.) A CNN trained on one person's 24 enrolment photos
(the first repetition of each letter in diffuse light, as `eval letters
--protocol enrolled` takes them; 400 augmented copies each) and tested on
that person's other photos, with the silhouette alone (--channels mask) or
the silhouette and the grey inside it (mask,grey: zero mean, unit spread;
mask,detail: less its local mean; mask,logdetail: the log grey less its
local mean over its local spread), the grey lit by a random gradient and
gamma in training. Photos from export_canonical (README.md here). --db
DB_PREFIX (export_canonical db) adds the person's rendered database to the
training, as `eval letters --protocol enrolled` does (--render-grey zero: a
grey network sees no shading on the renders).

  /usr/bin/python3 enrol_cnn.py /tmp/photos-hand1 --channels mask,grey --save lp.npy
"""
import argparse
import math
import time

import numpy as np
import torch
import torch.nn.functional as F

from canonical import load
from cnn import augment, network, log_probabilities, ALL_AUGMENTS

ap = argparse.ArgumentParser()
ap.add_argument('photos'); ap.add_argument('--channels', default='mask')
ap.add_argument('--copies', type=int, default=400); ap.add_argument('--epochs', type=int, default=4)
ap.add_argument('--width', type=int, default=8); ap.add_argument('--seed', type=int, default=1)
ap.add_argument('--light', type=float, default=0.6, help='random linear light gradient on grey')
ap.add_argument('--save', default='')
ap.add_argument('--db', default='')
ap.add_argument('--sigma', type=float, default=2)
ap.add_argument('--render-grey', default='keep', help='keep or zero')
a = ap.parse_args()
torch.manual_seed(a.seed); np.random.seed(a.seed); torch.set_num_threads(2)
rows, masks, greys, _ = load(a.photos)
letters = sorted(set(r[0] for r in rows))
index = {c: i for i, c in enumerate(letters)}
enrol = []
for c in letters:
    cand = [i for i, r in enumerate(rows) if r[0] == c and r[2] == 'dif']
    cand = cand or [i for i, r in enumerate(rows) if r[0] == c]
    enrol.append(min(cand, key=lambda i: int(rows[i][3])))
enrolled = set(enrol)
test = [i for i in range(len(rows)) if i not in enrolled]
m_all = torch.tensor(masks[:, :64, :64], dtype=torch.float32)[:, None] / 255
g_all = torch.tensor(greys[:, :64, :64], dtype=torch.float32)[:, None] / 255
y_all = torch.tensor([index[r[0]] for r in rows])


def blur(x, s):
    k = int(3 * s) * 2 + 1
    t = torch.arange(k).float() - k // 2
    w = torch.exp(-t * t / (2 * s * s)); w = w / w.sum()
    x = F.conv2d(F.pad(x, (k // 2,) * 4, mode='replicate'), w.view(1, 1, 1, k))
    return F.conv2d(x, w.view(1, 1, k, 1))


def normalise(m, g):
    """The second channel: grey (or its detail) inside the mask, zero mean, unit spread."""
    inside = (m > 0.5).float()
    if 'logdetail' in a.channels:
        # log grey less its local mean, over its local spread (inside the mask)
        lg = torch.log(g.clamp(min=1 / 255) + 0.02)
        den = blur(inside, a.sigma).clamp(min=1e-3)
        mu = blur(lg * inside, a.sigma) / den
        var = blur(((lg - mu) ** 2) * inside, a.sigma) / den
        g = (lg - mu) / (var.sqrt() + 0.05)
    elif 'detail' in a.channels:
        # grey less its local mean inside the mask (normalised convolution)
        num, den = blur(g * inside, 3), blur(inside, 3).clamp(min=1e-3)
        g = (g - num / den)
    n = inside.sum((2, 3), keepdim=True).clamp(min=1)
    mean = (g * inside).sum((2, 3), keepdim=True) / n
    spread = (((g - mean) * inside) ** 2).sum((2, 3), keepdim=True).div(n).sqrt()
    return (g - mean) / spread.clamp(min=1e-3) * inside


def lit(g):
    """A random linear light gradient and gamma, as other rooms light a hand."""
    b = g.shape[0]
    ang = torch.rand(b) * 2 * math.pi
    yy, xx = torch.meshgrid(torch.linspace(-1, 1, 64), torch.linspace(-1, 1, 64), indexing='ij')
    s = (torch.rand(b) * a.light).view(b, 1, 1)
    ramp = 1 + s * (torch.cos(ang).view(b, 1, 1) * xx + torch.sin(ang).view(b, 1, 1) * yy)
    gamma = torch.exp((torch.rand(b) - 0.5) * 0.8).view(b, 1, 1, 1)
    return (g * ramp[:, None]).clamp(min=0) ** gamma


def inputs(m, g):
    return m if a.channels == 'mask' else torch.cat([m, g], 1)


def finish(x):
    if x.shape[1] == 1:
        return x
    return torch.cat([x[:, :1], normalise(x[:, :1], x[:, 1:])], 1)


x = inputs(m_all[enrol], g_all[enrol])
y = y_all[enrol]
xr = yr = None
if a.db:
    drows, dmasks, dgreys, _ = load(a.db)
    xr = inputs(torch.tensor(dmasks[:, :64, :64], dtype=torch.float32)[:, None] / 255,
                torch.tensor(dgreys[:, :64, :64], dtype=torch.float32)[:, None] / 255)
    if a.render_grey == 'zero' and xr.shape[1] > 1:
        xr[:, 1:] = 0  # stays 0 through the augmentation and the normalisation
    yr = torch.tensor([index[r[0].split('~')[0]] for r in drows])
xt = finish(inputs(m_all[test], g_all[test])); yt = y_all[test]
net = network(x.shape[1], a.width, len(letters))
opt = torch.optim.AdamW(net.parameters(), 2e-3, weight_decay=1e-3)
n = len(enrol) * a.copies + (len(xr) if xr is not None else 0)
steps = a.epochs * math.ceil(n / 64)
sched = torch.optim.lr_scheduler.OneCycleLR(opt, 3e-3, total_steps=steps)
start = time.time()
for epoch in range(a.epochs):
    for batch in torch.randperm(n).split(64):
        photo = batch < len(enrol) * a.copies
        rows_b = batch[photo] % len(enrol)
        xb, yb = x[rows_b].clone(), y[rows_b]
        if xb.shape[1] > 1:
            xb = torch.cat([xb[:, :1], lit(xb[:, 1:])], 1)
        if xr is not None and (~photo).any():
            rr = batch[~photo] - len(enrol) * a.copies
            xb, yb = torch.cat([xb, xr[rr].clone()]), torch.cat([yb, yr[rr]])
        xb = finish(augment(xb, ALL_AUGMENTS))
        loss = F.cross_entropy(net(xb), yb, label_smoothing=0.1)
        opt.zero_grad(); loss.backward(); opt.step(); sched.step()
    acc = (log_probabilities(net, xt).argmax(1) == yt).float().mean().item()
    print(f'epoch {epoch}: test {acc:.3f} {time.time() - start:.0f} s', flush=True)
lp = log_probabilities(net, xt)
if a.save:
    np.save(a.save, lp.numpy())
p = lp.argmax(1)
print(f'{a.photos} {a.channels}: {(p == yt).float().mean().item():.3f}')
print(' '.join(f'{c}:{((p == i) & (yt == i)).sum().item() / max(1, (yt == i).sum().item()):.2f}'
               for i, c in enumerate(letters)))
