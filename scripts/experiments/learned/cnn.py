"""A small CNN on the canonical silhouette (issue #13, item 6).

Trained on one person's rendered database (export_canonical db) with domain
randomisation, tested on that person's photos (export_canonical photos).
Prints the photos' accuracy after each epoch (choose on one person only) and
the final per-letter accuracy; --save writes the photos' log-probabilities.

  python3 cnn.py DB_PREFIX PHOTOS_PREFIX PERSON [--epochs 4] [--seed 1] ...
"""
import argparse
import math
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

from canonical import letter, load, person_photos

ALL_AUGMENTS = 'affine,morph,close,elastic,cut,holes'


def parse():
    ap = argparse.ArgumentParser()
    ap.add_argument('db')
    ap.add_argument('photos')
    ap.add_argument('person')
    ap.add_argument('--epochs', type=int, default=4)
    ap.add_argument('--augment', default=ALL_AUGMENTS)
    ap.add_argument('--channels', default='mask', help="'mask' or 'mask,grey'")
    ap.add_argument('--width', type=int, default=16)
    ap.add_argument('--lr', type=float, default=3e-3)
    ap.add_argument('--seed', type=int, default=1)
    ap.add_argument('--threads', type=int, default=2)
    ap.add_argument('--save', default='')
    return ap.parse_args()


def inputs(masks, greys, channels):
    m = torch.tensor(masks[:, :64, :64], dtype=torch.float32)[:, None] / 255
    if 'grey' not in channels:
        return m
    # The grey level inside the silhouette, zero mean and unit spread per image.
    g = torch.tensor(greys[:, :64, :64], dtype=torch.float32)[:, None] / 255
    inside = (m > 0.5).float()
    n = inside.sum((2, 3), keepdim=True).clamp(min=1)
    mean = (g * inside).sum((2, 3), keepdim=True) / n
    spread = (((g - mean) * inside) ** 2).sum((2, 3), keepdim=True).div(n).sqrt()
    return torch.cat([m, (g - mean) / spread.clamp(min=1e-3) * inside], 1)


def uniform(b, half_width):
    return (torch.rand(b) * 2 - 1) * half_width


def affine(x):
    b = x.shape[0]
    turn, scale, aspect = uniform(b, math.radians(12)), 1 + uniform(b, 0.1), 1 + uniform(b, 0.1)
    theta = torch.zeros(b, 2, 3)
    theta[:, 0, 0] = torch.cos(turn) * scale * aspect
    theta[:, 0, 1] = -torch.sin(turn) * scale
    theta[:, 1, 0] = torch.sin(turn) * scale * aspect
    theta[:, 1, 1] = torch.cos(turn) * scale
    theta[:, 0, 2], theta[:, 1, 2] = uniform(b, 0.06), uniform(b, 0.06)
    grid = F.affine_grid(theta, x.shape, align_corners=False)
    return F.grid_sample(x, grid, align_corners=False)


def dilate(m, k):
    return F.max_pool2d(m, 2 * k + 1, 1, k)


def erode(m, k):
    return -F.max_pool2d(-m, 2 * k + 1, 1, k)


def with_mask(x, m, half):
    """x with its silhouette replaced by m in a random half of the batch."""
    pick = (torch.rand(x.shape[0], 1, 1, 1) < half).float()
    m = pick * m + (1 - pick) * x[:, :1]
    return torch.cat([m, x[:, 1:] * (m > 0.5).float()], 1)


def augment(x, which):
    """Domain randomisation of a batch of canonical hands (channel 0 the mask)."""
    b = x.shape[0]
    if 'affine' in which:
        x = affine(x)
    if 'morph' in which:  # fingers thicker or thinner: the mask's edge moved
        k = int(np.random.choice([0, 1, 2]))
        if k:
            pick = (torch.rand(b, 1, 1, 1) < 0.5).float()
            x = with_mask(x, pick * dilate(x[:, :1], k) + (1 - pick) * erode(x[:, :1], k), 1)
    if 'close' in which:  # the gaps between touching fingers filled
        k = int(np.random.choice([1, 2, 3]))
        x = with_mask(x, erode(dilate(x[:, :1], k), k), 0.5)
    if 'elastic' in which:
        shift = F.interpolate(torch.randn(b, 2, 8, 8) * 0.03, size=(64, 64), mode='bicubic',
                              align_corners=False).permute(0, 2, 3, 1)
        identity = torch.eye(2, 3).unsqueeze(0).repeat(b, 1, 1)
        x = F.grid_sample(x, F.affine_grid(identity, x.shape, align_corners=False) + shift,
                          align_corners=False)
    if 'cut' in which:  # the wrist cut at another height, in half the batch
        rows = torch.arange(64).view(1, 1, 64, 1).float()
        height = 64 - torch.rand(b).view(b, 1, 1, 1) * 12
        x = x * ((rows < height) | (torch.rand(b, 1, 1, 1) < 0.5)).float()
    if 'holes' in which:  # shadow holes in a quarter of the masks
        for i in np.random.choice(b, b // 4, replace=False):
            cx, cy, r = np.random.randint(16, 48), np.random.randint(16, 48), np.random.randint(2, 6)
            x[i, :, cy - r:cy + r, cx - r:cx + r] = 0
    return x


def network(channels, width, classes):
    layers, c = [], channels
    for w in [width, 2 * width, 4 * width, 4 * width]:
        layers += [nn.Conv2d(c, w, 3, padding=1), nn.BatchNorm2d(w), nn.ReLU(), nn.MaxPool2d(2)]
        c = w
    return nn.Sequential(*layers, nn.Flatten(), nn.Dropout(0.3), nn.Linear(c * 16, 256),
                         nn.ReLU(), nn.Dropout(0.3), nn.Linear(256, classes))


def log_probabilities(net, x):
    net.eval()
    with torch.no_grad():
        out = torch.cat([F.log_softmax(net(x[i:i + 256]), 1) for i in range(0, len(x), 256)])
    net.train()
    return out


def main():
    a = parse()
    torch.manual_seed(a.seed)
    np.random.seed(a.seed)
    torch.set_num_threads(a.threads)
    rows, masks, greys, _ = load(a.db)
    names = [letter(r) for r in rows]
    classes = sorted(set(names))
    index = {c: i for i, c in enumerate(classes)}
    x, y = inputs(masks, greys, a.channels), torch.tensor([index[n] for n in names])
    photo_rows, photo_masks, photo_greys, _ = load(a.photos)
    picked, labels = person_photos(photo_rows, a.person, set(classes))
    xt = inputs(photo_masks[picked], photo_greys[picked], a.channels)
    yt = torch.tensor([index[n] for n in labels])
    net = network(x.shape[1], a.width, len(classes))
    opt = torch.optim.AdamW(net.parameters(), 2e-3, weight_decay=1e-3)
    steps = a.epochs * math.ceil(len(x) / 64)
    schedule = torch.optim.lr_scheduler.OneCycleLR(opt, a.lr, total_steps=steps)
    start = time.time()
    for epoch in range(a.epochs):
        right = 0
        for batch in torch.randperm(len(x)).split(64):
            out = net(augment(x[batch].clone(), a.augment))
            loss = F.cross_entropy(out, y[batch], label_smoothing=0.1)
            opt.zero_grad()
            loss.backward()
            opt.step()
            schedule.step()
            right += (out.argmax(1) == y[batch]).sum().item()
        photos = (log_probabilities(net, xt).argmax(1) == yt).float().mean().item()
        print(f'epoch {epoch}: renders {right / len(x):.3f} (augmented), photos {photos:.3f}, '
              f'{time.time() - start:.0f} s', flush=True)
    lp = log_probabilities(net, xt)
    if a.save:
        np.save(a.save, lp.numpy())
    predicted = lp.argmax(1)
    print(f'{a.person}: {(predicted == yt).float().mean().item():.3f}')
    print('per letter', ' '.join(
        f'{c}:{((predicted == i) & (yt == i)).sum().item() / max(1, (yt == i).sum().item()):.2f}'
        for i, c in enumerate(classes)))


if __name__ == '__main__':
    main()
