// Shaping a pose with the expression presets, as a pure step the Editor takes: from the
// document, the pose being edited and the session so far (which pose, the positions it
// started from, the mix, the positions it produced) to the next document and session.
// Hand edits made since the last step are kept, as offsets from what it produced.
import { addKeyframe, positionsOf, renameAfterPose, setKeyframe, setPose, type Pair, type RecipeDoc } from '../editor/document.ts';
import { EXPRESSIONS, expressionPose, type MixEntry } from './presets.ts';

export interface ExpressionSession {
  key: number;
  base: Pair[];
  mix: MixEntry[];
  applied: Pair[];
}

/**
 * Apply `chosen` at `intensity` (0…1.5) as the last entry of the mix. Without a session, a
 * new one starts on pose `poseKey`; from the neutral pose a new pose is made after it, so
 * "neutral → expression → neutral" is one choice. A pose with a generic name takes the
 * expression's. Null when there is nothing to do (no landmark anchors, nothing chosen).
 * Throws if the presets cannot be applied (the eye landmarks are missing, say).
 */
export function shapeExpression(doc: RecipeDoc, poseKey: number, current: ExpressionSession | null, chosen: string, intensity: number): { doc: RecipeDoc; session: ExpressionSession } | null {
  let d = doc;
  if (!d.anchors.some((a) => a.landmark !== undefined)) return null;
  let session = current;
  let base: Pair[];
  if (session) {
    const s = session;
    const now = positionsOf(d, s.key);
    base = s.base.map((p, i) => [p[0] + now[i][0] - s.applied[i][0], p[1] + now[i][1] - s.applied[i][1]] as Pair);
  } else {
    if (!chosen) return null;
    let k = poseKey;
    if (k === 0) {
      d = addKeyframe(d, 0);
      k = 1;
    }
    base = positionsOf(d, k).map((p) => [p[0], p[1]] as Pair);
    session = { key: k, base, mix: [], applied: base };
  }
  const mix = session.mix.length ? [...session.mix] : [{ expression: chosen, intensity }];
  mix[mix.length - 1] = { expression: chosen, intensity };
  const applied = expressionPose(d.anchors, base, mix.filter((m) => m.expression));
  let next = setPose(d, session.key, applied);
  const kf = next.keyframes[session.key];
  const label = mix.filter((m) => m.expression).map((m) => EXPRESSIONS[m.expression].label.toLowerCase()).join(' + ') || 'neutral';
  const generic = !kf.name || /^(pose \d+|expression|neutral)$/.test(kf.name) || Object.values(EXPRESSIONS).some((e) => kf.name!.startsWith(e.label.toLowerCase()));
  if (generic) {
    next = renameAfterPose(next, next.keyframes.map((k, i) => (i === session!.key ? label : k.name)));
    next = setKeyframe(next, session.key, { name: label });
  }
  return { doc: next, session: { key: session.key, base, mix, applied } };
}

/** "Happy 100 % + Surprise 40 %": the mix as a person reads it. */
export function mixText(mix: MixEntry[]): string {
  return mix.filter((m) => m.expression).map((m) => `${EXPRESSIONS[m.expression].label} ${Math.round(m.intensity * 100)} %`).join(' + ');
}
