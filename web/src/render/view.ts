// The view transform shared by both panes: image pixels ↔ screen (CSS) pixels inside a pane.
// Branded types keep the two coordinate systems from mixing by accident.

export type ImagePoint = { readonly x: number; readonly y: number; readonly __space: 'image' };
export type ScreenPoint = { readonly x: number; readonly y: number; readonly __space: 'screen' };

export const imagePoint = (x: number, y: number) => ({ x, y }) as ImagePoint;
export const screenPoint = (x: number, y: number) => ({ x, y }) as ScreenPoint;

export const MIN_ZOOM = 0.05;
export const MAX_ZOOM = 16;

export class ViewTransform {
  /** Screen px per image px. */
  scale = 1;
  /** Screen position of image (−0.5, −0.5), the photo's top-left edge. */
  panX = 0;
  panY = 0;

  toScreen(p: { x: number; y: number }): ScreenPoint {
    return screenPoint(this.panX + (p.x + 0.5) * this.scale, this.panY + (p.y + 0.5) * this.scale);
  }

  toImage(p: { x: number; y: number }): ImagePoint {
    return imagePoint((p.x - this.panX) / this.scale - 0.5, (p.y - this.panY) / this.scale - 0.5);
  }

  /** Fit a `w`×`h` image into a `vw`×`vh` pane, centred. */
  fit(w: number, h: number, vw: number, vh: number): void {
    this.scale = Math.max(MIN_ZOOM, Math.min(vw / w, vh / h));
    this.panX = (vw - w * this.scale) / 2;
    this.panY = (vh - h * this.scale) / 2;
  }

  /** Zoom by `factor` keeping the screen point `at` fixed. */
  zoomAt(factor: number, at: { x: number; y: number }): void {
    const next = Math.max(MIN_ZOOM, Math.min(MAX_ZOOM, this.scale * factor));
    const f = next / this.scale;
    this.panX = at.x - (at.x - this.panX) * f;
    this.panY = at.y - (at.y - this.panY) * f;
    this.scale = next;
  }

  pan(dx: number, dy: number): void {
    this.panX += dx;
    this.panY += dy;
  }
}
