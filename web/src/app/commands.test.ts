import { beforeAll, describe, expect, it, vi } from 'vitest';
import { loadCoreNode } from '../core/node.js';
import { addAnchor, emptyDoc, positionsOf, type RecipeDoc } from '../editor/document.ts';
import { COMMANDS, Commands, matches, type Services } from './commands.ts';
import { Editor } from './editor.ts';

let validate: (d: RecipeDoc) => void;
beforeAll(async () => {
  const core = await loadCoreNode();
  validate = (d) => core.Recipe.parse(JSON.stringify(d)).free();
});

function setup() {
  let d = emptyDoc(200, 200, 'p.png');
  for (const [x, y] of [[80, 80], [120, 80], [100, 100]]) d = addAnchor(d, x, y);
  const editor = new Editor({ doc: d, photo: { name: 'p.png', width: 200, height: 200, data: new Uint8ClampedArray(200 * 200 * 4) } }, validate);
  let exporting = false;
  const cam = { on: false, live: false, recording: false };
  const services = {
    ready: () => true, togglePlay: vi.fn(), zoomBy: vi.fn(), fit: vi.fn(), newProject: vi.fn(), forget: vi.fn(),
    exportRecipe: vi.fn(), embed: vi.fn(), help: vi.fn(), exporting: () => exporting, runExport: vi.fn(async () => {}), cancelExport: vi.fn(),
    findFace: vi.fn(), finding: () => false, cancelFind: vi.fn(), photoOpened: vi.fn(() => false), autoFind: () => false, focusAnchor: vi.fn(), poseFolds: () => false, fixFolds: vi.fn(), combineExpression: vi.fn(), notice: vi.fn(),
    intensity: () => 1, useCamera: vi.fn(async () => {}), cameraOn: () => cam.on, cameraLive: () => cam.live, recording: () => cam.recording,
    takeNeutral: vi.fn(), record: vi.fn(), stopRecording: vi.fn(async () => {}), matchPhoto: vi.fn(),
  } satisfies Services;
  const commands = new Commands({ editor, services });
  const key = (k: string, o: { mod?: boolean; shift?: boolean; alt?: boolean; target?: unknown } = {}) => {
    const e = { key: k, ctrlKey: !!o.mod, metaKey: false, shiftKey: !!o.shift, altKey: !!o.alt, target: (o.target ?? null) as EventTarget | null, preventDefault: vi.fn() };
    const handled = commands.keydown(e);
    return { handled, prevented: e.preventDefault.mock.calls.length > 0 };
  };
  const handle = (id: number, view = 'destination') => ({ tagName: 'BUTTON', dataset: { anchor: String(id), view } });
  return { editor, services, commands, key, handle, cam, setExporting: (v: boolean) => (exporting = v) };
}

describe('commands', () => {
  it('offers the camera’s steps only when each can act: Take neutral with the camera on, Record once live, Stop while recording', () => {
    const { commands, cam, setExporting } = setup();
    const on = (id: string) => commands.isEnabled(id);
    expect([on('use-camera'), on('take-neutral'), on('record'), on('record-stop'), on('match-photo')]).toEqual([true, false, false, false, true]);
    cam.on = true;
    expect([on('take-neutral'), on('record')]).toEqual([true, false]);
    cam.live = true;
    expect([on('record'), on('record-stop')]).toEqual([true, false]);
    cam.recording = true;
    expect([on('record'), on('record-stop')]).toEqual([false, true]);
    setExporting(true);
    expect(on('use-camera')).toBe(false);
  });

  it('each command is defined once, with a label', () => {
    const ids = COMMANDS.map((c) => c.id);
    expect(new Set(ids).size).toBe(ids.length);
    for (const c of COMMANDS) expect(c.label.length).toBeGreaterThan(0);
  });

  it('matches key combos: Mod is Ctrl or ⌘, Shift is exact where a combo has Mod, free otherwise', () => {
    const ev = (key: string, o: { ctrl?: boolean; meta?: boolean; shift?: boolean } = {}) => ({ key, ctrlKey: !!o.ctrl, metaKey: !!o.meta, shiftKey: !!o.shift });
    expect(matches(ev('z', { ctrl: true }), 'Mod+Z')).toBe(true);
    expect(matches(ev('z', { meta: true }), 'Mod+Z')).toBe(true);
    expect(matches(ev('Z', { ctrl: true, shift: true }), 'Mod+Z')).toBe(false);
    expect(matches(ev('Z', { ctrl: true, shift: true }), 'Mod+Shift+Z')).toBe(true);
    expect(matches(ev('z'), 'Mod+Z')).toBe(false);
    expect(matches(ev('ArrowLeft', { shift: true }), 'ArrowLeft')).toBe(true);
    expect(matches(ev(' '), 'Space')).toBe(true);
  });

  it('undo and redo run from their keys only when there is something to undo or redo', () => {
    const { editor, key, commands } = setup();
    expect(commands.isEnabled('undo')).toBe(false);
    expect(key('z', { mod: true })).toEqual({ handled: false, prevented: false });
    editor.nudge('destination', 0, 5, 0, false);
    expect(commands.isEnabled('undo')).toBe(true);
    expect(key('z', { mod: true }).handled).toBe(true);
    expect(positionsOf(editor.committed, 1)[0]).toEqual([80, 80]);
    expect(key('Z', { mod: true, shift: true }).handled).toBe(true);
    expect(positionsOf(editor.committed, 1)[0]).toEqual([85, 80]);
    editor.undo();
    expect(key('y', { mod: true }).handled).toBe(true);
    expect(positionsOf(editor.committed, 1)[0]).toEqual([85, 80]);
  });

  it('keys typed into a field stay there, except Escape', () => {
    const { editor, key } = setup();
    editor.nudge('destination', 0, 5, 0, false);
    editor.select([1]);
    const field = { tagName: 'INPUT' };
    expect(key('z', { mod: true, target: field }).handled).toBe(false);
    expect(key('Delete', { target: field }).handled).toBe(false);
    expect(editor.committed.anchors).toHaveLength(3);
    editor.preview(editor.committed);
    expect(key('Escape', { target: field }).handled).toBe(true);
    expect(editor.live).toBeNull();
  });

  it('Delete removes the selection, or the focused handle when it is not selected', () => {
    const { editor, key, commands, handle } = setup();
    expect(commands.isEnabled('delete')).toBe(false);
    expect(key('Delete').handled).toBe(false);
    editor.select([0]);
    expect(key('Backspace').handled).toBe(true);
    expect(editor.committed.anchors.map((a) => a.x)).toEqual([120, 100]);
    expect(key('Delete', { target: handle(1) }).handled).toBe(true);
    expect(editor.committed.anchors.map((a) => a.x)).toEqual([120]);
  });

  it('arrow keys go from anchor to anchor; on a picked-up anchor they move it by 1 px, 10 with Shift', () => {
    const { editor, key, handle, services } = setup();
    expect(key('ArrowRight').handled).toBe(false);
    // Anchors at (80, 80), (120, 80), (100, 100): right from 0 is 1, down from 0 is 2.
    key('ArrowRight', { target: handle(0) });
    expect(services.focusAnchor).toHaveBeenLastCalledWith('destination', 1);
    key('ArrowDown', { target: handle(0, 'source') });
    expect(services.focusAnchor).toHaveBeenLastCalledWith('source', 2);
    expect(editor.canUndo).toBe(false);
    // Enter picks anchor 2 up: now the arrows move it.
    key('Enter', { target: handle(2) });
    expect([...editor.selection]).toEqual([2]);
    key('ArrowRight', { target: handle(2) });
    key('ArrowDown', { target: handle(2), shift: true });
    expect(positionsOf(editor.committed, 1)[2]).toEqual([101, 110]);
    key('ArrowLeft', { target: handle(2, 'source') });
    expect(editor.committed.anchors[2]).toMatchObject({ x: 99, y: 100 });
    // Escape puts it down: the arrows go between anchors again.
    key('Escape', { target: handle(2) });
    expect(editor.selection.size).toBe(0);
    key('ArrowUp', { target: handle(2) });
    expect(services.focusAnchor).toHaveBeenLastCalledWith('destination', 1); // (101, 110) → (120, 80), nearer straight up than (80, 80)
    expect(editor.committed.anchors[2]).toMatchObject({ x: 99, y: 100 });
    key('End', { target: handle(0) });
    expect(services.focusAnchor).toHaveBeenLastCalledWith('destination', 2);
  });

  it('Space pans while held (not on a button); on a handle it selects the anchor', () => {
    const { editor, key, commands, handle } = setup();
    expect(key(' ').handled).toBe(true);
    expect(editor.panHeld).toBe(true);
    commands.keyup({ key: ' ' });
    expect(editor.panHeld).toBe(false);
    key(' ', { target: handle(1) });
    expect(editor.panHeld).toBe(false);
    expect([...editor.selection]).toEqual([1]);
  });

  it('enabled states follow the document: removing, moving and pairing poses and anchors', () => {
    const { editor, commands, setExporting } = setup();
    editor.setActivePose(0);
    expect(commands.isEnabled('kf-earlier')).toBe(false);
    expect(commands.isEnabled('kf-later')).toBe(true);
    expect(commands.isEnabled('kf-remove')).toBe(true);
    void commands.run('kf-remove');
    expect(editor.committed.keyframes).toHaveLength(1);
    expect(commands.isEnabled('kf-remove')).toBe(false);
    expect(commands.isEnabled('pair')).toBe(false);
    editor.select([0, 1]);
    expect(commands.isEnabled('pair')).toBe(true);
    void commands.run('pair');
    expect(editor.committed.anchors[0].mirror).toBe(1);
    editor.select([0]);
    expect(commands.isEnabled('pair')).toBe(true); // unpair
    expect(commands.isEnabled('export-gif')).toBe(true);
    setExporting(true);
    expect(commands.isEnabled('export-gif')).toBe(false);
  });

  it('keyframe actions edit the pose being edited and move the editing with it', async () => {
    const { editor, commands } = setup();
    editor.setActivePose(1);
    await commands.run('kf-add');
    expect(editor.committed.keyframes).toHaveLength(3);
    expect(editor.poseKey()).toBe(2);
    await commands.run('kf-earlier');
    expect(editor.poseKey()).toBe(1);
    expect(editor.committed.keyframes[1].name).toBe('pose 2');
  });
});
