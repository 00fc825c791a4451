import { describe, expect, it } from 'vitest';
import { HintPolicy } from './hints.ts';

const sample = { landmarks: false, expression: false };
const found = { landmarks: true, expression: false };
const smiling = { landmarks: true, expression: true };

describe('first-run hints', () => {
  it('show the step the project has reached, and go away once done', () => {
    const h = new HintPolicy(null);
    expect(h.current(sample)).toBe('photo');
    // Find face on the sample skips the upload hint: the expression is what comes next.
    expect(h.current(found)).toBe('expression');
    h.did('photo');
    expect(h.current(sample)).toBeNull();
    expect(h.current(found)).toBe('expression');
    h.did('expression');
    expect(h.current(found)).toBeNull();
    expect(h.current(smiling)).toBe('download');
    h.did('download');
    expect(h.current(smiling)).toBeNull();
    expect(h.serialise()).toBe('off');
  });

  it('doing a later step does the earlier ones; what is done survives a reload', () => {
    const h = new HintPolicy(null);
    h.did('expression');
    const again = new HintPolicy(h.serialise());
    expect(again.current(sample)).toBeNull();
    expect(again.current(found)).toBeNull();
    expect(again.current(smiling)).toBe('download');
  });

  it('"Hide tips" ends them all, for good', () => {
    const h = new HintPolicy(null);
    h.hideAll();
    expect(h.current(sample)).toBeNull();
    expect(new HintPolicy(h.serialise()).current(smiling)).toBeNull();
    // Garbage in storage is ignored, not thrown on.
    expect(new HintPolicy('photo,nonsense').current(found)).toBe('expression');
  });
});
