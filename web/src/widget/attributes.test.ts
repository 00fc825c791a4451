import { describe, expect, it } from 'vitest';
import { boolAttr, methodAttr, playOnAttr, safeImageUrl, safeRecipeUrl } from './attributes.ts';

const base = 'https://example.org/page/';

describe('widget attributes', () => {
  it('allows http(s), blob and data:image URLs only', () => {
    expect(safeImageUrl('photo.jpg', base)).toBe('https://example.org/page/photo.jpg');
    expect(safeImageUrl('http://cdn.example.com/a.png', base)).toBe('http://cdn.example.com/a.png');
    expect(safeImageUrl('blob:https://example.org/123', base)).toBe('blob:https://example.org/123');
    expect(safeImageUrl('data:image/png;base64,AAAA', base)).toBe('data:image/png;base64,AAAA');
    for (const bad of ['javascript:alert(1)', 'data:text/html,<script>', 'data:image/svg+xml,<svg onload=alert(1)>', 'file:///etc/passwd', ' ', 'vbscript:x']) {
      expect(() => safeImageUrl(bad, base), bad).toThrow(expect.objectContaining({ code: 'BAD_SRC' }));
    }
    expect(() => safeImageUrl(null, base)).toThrow(/no photo/);
    expect(safeRecipeUrl('r.json', base)).toBe('https://example.org/page/r.json');
    expect(() => safeRecipeUrl('javascript:1', base)).toThrow(expect.objectContaining({ code: 'BAD_RECIPE' }));
  });

  it('parses booleans, play-on and method', () => {
    expect(boolAttr(null)).toBe(false);
    expect(boolAttr('')).toBe(true);
    expect(boolAttr('false')).toBe(false);
    expect(playOnAttr('hover', false)).toBe('hover');
    expect(playOnAttr('HOVER ', false)).toBe('hover');
    expect(playOnAttr('bogus', true)).toBe('load');
    expect(playOnAttr(null, false)).toBe(null);
    expect(methodAttr('RBF')).toBe('rbf');
    expect(methodAttr(null)).toBe(null);
    expect(() => methodAttr('<img src=x>')).toThrow(expect.objectContaining({ code: 'BAD_METHOD' }));
  });
});
