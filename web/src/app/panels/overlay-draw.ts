// Drawing the overlays over a pane, in screen space: folded triangles (red), the mesh, the
// mirror links, the sigma rings and the selection box; and the difference heat map. Pure
// drawing from what it is given: the viewport panel decides when.
import { positionsOf, sources, type Pair, type Space } from '../../editor/document.ts';
import type { Editor } from '../editor.ts';
import type { FrameResult, MeshInfo } from '../render-session.ts';

export interface OverlayInput {
  editor: Editor;
  view: Space;
  mesh: MeshInfo | null;
  /** The last full frame of the edited pose, when the preview shows it (folds). */
  poseFrame: FrameResult | null;
}

export function drawOverlay(canvas: HTMLCanvasElement, w: number, h: number, { editor, view: v, mesh, poseFrame }: OverlayInput): void {
  const dpr = window.devicePixelRatio || 1;
  if (canvas.width !== Math.round(w * dpr) || canvas.height !== Math.round(h * dpr)) {
    canvas.width = Math.round(w * dpr);
    canvas.height = Math.round(h * dpr);
  }
  const ctx = canvas.getContext('2d')!;
  ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
  ctx.clearRect(0, 0, w, h);
  const d = editor.doc;
  const view = editor.view;
  const user = v === 'source' ? sources(d) : positionsOf(d, editor.poseKey(d));
  const n = user.length;
  // All vertices of the mesh: user anchors (in this view) then pins (never move; the
  // engine's, as the render session took them from this mesh).
  const all: Pair[] = mesh ? [...user, ...editor.enginePins] : [...user];
  const S = all.map(([x, y]) => view.toScreen({ x, y }));
  const meshOk = mesh !== null && mesh.allSources.length / 2 === all.length;
  const sel = editor.selection;
  if (meshOk && v === 'destination' && editor.overlays.folds && poseFrame && poseFrame.foldedTriangles.length) {
    ctx.fillStyle = 'rgba(220, 38, 38, 0.45)';
    for (const t of poseFrame.foldedTriangles) {
      const [a, b, c] = [mesh.triangles[3 * t], mesh.triangles[3 * t + 1], mesh.triangles[3 * t + 2]];
      ctx.beginPath();
      ctx.moveTo(S[a].x, S[a].y);
      ctx.lineTo(S[b].x, S[b].y);
      ctx.lineTo(S[c].x, S[c].y);
      ctx.closePath();
      ctx.fill();
    }
  }
  if (meshOk && editor.overlays.mesh) {
    ctx.strokeStyle = 'rgba(56, 189, 248, 0.85)';
    ctx.lineWidth = 1;
    ctx.beginPath();
    const tr = mesh.triangles;
    for (let t = 0; t < tr.length; t += 3) {
      const [a, b, c] = [S[tr[t]], S[tr[t + 1]], S[tr[t + 2]]];
      ctx.moveTo(a.x, a.y);
      ctx.lineTo(b.x, b.y);
      ctx.lineTo(c.x, c.y);
      ctx.closePath();
    }
    ctx.stroke();
  }
  // Mirror links.
  ctx.strokeStyle = 'rgba(56, 189, 248, 0.5)';
  ctx.setLineDash([3, 4]);
  ctx.beginPath();
  d.anchors.forEach((a, i) => {
    if (a.mirror !== undefined && a.mirror > i && S[a.mirror]) {
      ctx.moveTo(S[i].x, S[i].y);
      ctx.lineTo(S[a.mirror].x, S[a.mirror].y);
    }
  });
  ctx.stroke();
  ctx.setLineDash([]);
  // Sigma rings: all when the overlay is on, the selected ones always.
  for (let i = 0; i < n; i++) {
    if (!editor.overlays.rings && !sel.has(i)) continue;
    const r = editor.sigmaOf(i) * view.scale;
    if (!(r > 0)) continue;
    ctx.strokeStyle = sel.has(i) ? 'rgba(249, 115, 22, 0.95)' : 'rgba(250, 204, 21, 0.7)';
    ctx.lineWidth = sel.has(i) ? 2 : 1;
    ctx.beginPath();
    ctx.arc(S[i].x, S[i].y, r, 0, 2 * Math.PI);
    ctx.stroke();
  }
  const box = editor.box;
  if (box && box.view === v) {
    ctx.strokeStyle = '#f97316';
    ctx.fillStyle = 'rgba(249, 115, 22, 0.12)';
    const x = Math.min(box.from.x, box.to.x);
    const y = Math.min(box.from.y, box.to.y);
    ctx.fillRect(x, y, Math.abs(box.to.x - box.from.x), Math.abs(box.to.y - box.from.y));
    ctx.strokeRect(x, y, Math.abs(box.to.x - box.from.x), Math.abs(box.to.y - box.from.y));
  }
}

/** The difference between a frame and the photo as a heat map: dark red (small) → yellow →
 * white (large), like the paper's difference images. */
export function drawDiff(canvas: HTMLCanvasElement, f: FrameResult, photo: { width: number; height: number; data: Uint8ClampedArray }): void {
  if (f.width !== photo.width || f.height !== photo.height) return;
  canvas.width = photo.width;
  canvas.height = photo.height;
  const out = new ImageData(photo.width, photo.height);
  const a = new Uint8Array(f.pixels);
  const b = photo.data;
  const o = out.data;
  for (let i = 0; i < a.length; i += 4) {
    const d = Math.abs(a[i] - b[i]) + Math.abs(a[i + 1] - b[i + 1]) + Math.abs(a[i + 2] - b[i + 2]);
    if (d === 0) continue;
    const v = Math.min(1, d / 120);
    o[i] = 255;
    o[i + 1] = Math.round(255 * Math.min(1, v * 1.6));
    o[i + 2] = Math.round(255 * Math.max(0, v * 2 - 1));
    o[i + 3] = Math.round(120 + 135 * v);
  }
  canvas.getContext('2d')!.putImageData(out, 0, 0);
}

/** What the warning under the preview says about a frame (folds, conditioning), or ''. */
export function warningText(f: FrameResult): string {
  const folded = f.foldedTriangles.length;
  if (folded > 0) return `${folded} triangle${folded > 1 ? 's fold' : ' folds'} over (red): this pose pulls part of the photo through itself. Move the anchors back, or add anchors between them.`;
  if (f.foldPixels > 0) return `The warp folds over at ${f.foldPixels} pixels: lower sigma, add smoothing, or move the anchors apart.`;
  if (f.illConditioned) return `The RBF system is ill-conditioned (condition ${f.condition.toExponential(1)}): lower sigma or add smoothing.`;
  return '';
}
