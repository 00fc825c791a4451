"""Independent reference for the CLI: piecewise affine (scipy Delaunay of the source anchors,
barycentric backward map, bilinear sampling) and displacement-form Gaussian RBF (numpy solve),
compared with `facewarp warp` output in the pixels that either warp changes.

usage: python3 scripts/reference_check.py IMAGE SRC.json DST.json SIGMA [--no-pin]
       (needs numpy, scipy, pillow; reads /tmp/cli-piecewise.png and /tmp/cli-rbf.png)
"""
import json, sys, numpy as np
from PIL import Image
from scipy.spatial import Delaunay
from scipy.ndimage import map_coordinates
nopin = '--no-pin' in sys.argv
args = [a for a in sys.argv[1:] if a != '--no-pin']
img_path, srcj, dstj = args[:3]
sigma = float(args[3]) if len(args) > 3 else 6.0
src_img = np.asarray(Image.open(img_path).convert('RGBA')).astype(np.float64)
H, W = src_img.shape[:2]
S = np.array(json.load(open(srcj)), float); D = np.array(json.load(open(dstj)), float)
corners = np.zeros((0, 2)) if nopin else np.array([[0,0],[W-1,0],[W-1,H-1],[0,H-1]], float)
S2 = np.vstack([S, corners]); D2 = np.vstack([D, corners])
yy, xx = np.mgrid[0:H, 0:W]
P = np.stack([xx.ravel(), yy.ravel()], 1).astype(float)
def sample(mx, my):
    out = np.zeros((H*W, 4))
    for c in range(4):
        out[:, c] = map_coordinates(src_img[:, :, c], [my, mx], order=1, mode='nearest')
    return np.clip(np.round(out), 0, 255).reshape(H, W, 4)
simp = Delaunay(S2).simplices
mx = P[:,0].copy(); my = P[:,1].copy(); done = np.zeros(len(P), bool)
for t in simp:
    d = D2[t]; s = S2[t]
    T = np.array([[d[1,0]-d[0,0], d[2,0]-d[0,0]],[d[1,1]-d[0,1], d[2,1]-d[0,1]]])
    if abs(np.linalg.det(T)) < 1e-12: continue
    lo = np.floor(d.min(0)).astype(int); hi = np.ceil(d.max(0)).astype(int)
    sel = np.where((P[:,0]>=lo[0])&(P[:,0]<=hi[0])&(P[:,1]>=lo[1])&(P[:,1]<=hi[1])&~done)[0]
    uv = np.linalg.solve(T, (P[sel]-d[0]).T).T
    inside = (uv[:,0]>=-1e-9)&(uv[:,1]>=-1e-9)&(uv.sum(1)<=1+1e-9)
    idx = sel[inside]; uv = uv[inside]
    q = s[0] + uv[:,0:1]*(s[1]-s[0]) + uv[:,1:2]*(s[2]-s[0])
    mx[idx] = q[:,0]; my[idx] = q[:,1]; done[idx] = True
ref_pw = sample(mx, my)
# displacement-form RBF, backward map centred at destinations, one sigma
G = np.exp(-((D2[:,None,:]-D2[None,:,:])**2).sum(-1)/(2*sigma**2))
w = np.linalg.solve(G, S2-D2)
K = np.exp(-((P[:,None,:]-D2[None,:,:])**2).sum(-1)/(2*sigma**2))
q = P + K@w
ref_rbf = sample(q[:,0], q[:,1])
Image.fromarray(ref_pw.astype(np.uint8)).save('/tmp/ref-piecewise.png')
Image.fromarray(ref_rbf.astype(np.uint8)).save('/tmp/ref-rbf.png')
gray = lambda a: a[...,:3] @ [0.299, 0.587, 0.114]
for name, ref, outp in [('piecewise', ref_pw, '/tmp/cli-piecewise.png'), ('rbf', ref_rbf, '/tmp/cli-rbf.png')]:
    out = np.asarray(Image.open(outp).convert('RGBA')).astype(float)
    changed = (np.abs(ref - src_img).max(-1) > 0) | (np.abs(out - src_img).max(-1) > 0)
    diff = np.abs(gray(out) - gray(ref))
    print(f"{name}: changed px {changed.sum()}, mean |diff| in changed {diff[changed].mean():.3f}, max {diff.max():.1f}, p99 {np.percentile(diff[changed],99):.2f}")
