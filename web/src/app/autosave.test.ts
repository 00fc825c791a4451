import { describe, expect, it, vi } from 'vitest';
import { emptyDoc } from '../editor/document.ts';
import type { SavedProject } from '../storage/idb.ts';
import { Autosave, type AutosaveDeps, type TabChannel } from './autosave.ts';
import type { Project } from './editor.ts';

function setup(opts: { outcome?: 'saved' | 'conflict'; encode?: () => Promise<Blob> } = {}) {
  const saved: SavedProject[] = [];
  const notices: { text: string; actions: string[]; run: Record<string, () => void> }[] = [];
  let listener: ((e: MessageEvent) => void) | null = null;
  const posted: unknown[] = [];
  const channel: TabChannel = { postMessage: (m) => posted.push(m), addEventListener: (_t, fn) => (listener = fn) };
  let project: Project = { doc: emptyDoc(10, 10, 'a.png'), photo: { name: 'a.png', width: 10, height: 10, data: new Uint8ClampedArray(400) } };
  let outcome = opts.outcome ?? 'saved';
  const store = {
    save: vi.fn(async (p: SavedProject) => {
      if (outcome === 'saved') saved.push(p);
      return outcome;
    }),
    forgetAll: vi.fn(async () => {}),
    load: vi.fn(async (): Promise<SavedProject | null> => null),
    setAside: vi.fn(async () => {}),
    isQuotaError: () => false,
  };
  const deps: AutosaveDeps = {
    store, channel, project: () => project,
    encode: opts.encode ?? (async () => new Blob(['png'])),
    notice: (text, actions = []) => notices.push({ text, actions: actions.map((a) => a.label), run: Object.fromEntries(actions.map((a) => [a.label, a.run])) }),
    reload: vi.fn(), download: vi.fn(), delayMs: 5, now: () => 1000, tab: 'me', persist: vi.fn(async () => true),
  };
  const a = new Autosave(deps);
  return {
    a, store, saved, notices, posted, persist: deps.persist,
    setProject: (p: Project) => (project = p),
    setOutcome: (o: 'saved' | 'conflict') => (outcome = o),
    fromOtherTab: (m: unknown) => listener?.({ data: m } as MessageEvent),
  };
}

describe('Autosave', () => {
  it('asks the browser to keep its storage once, after the first save', async () => {
    const s = setup();
    expect(s.persist).not.toHaveBeenCalled();
    s.a.schedule();
    await vi.waitFor(() => expect(s.saved).toHaveLength(1));
    expect(s.persist).toHaveBeenCalledTimes(1);
    s.setProject({ doc: emptyDoc(10, 10, 'b.png'), photo: { name: 'b.png', width: 10, height: 10, data: new Uint8ClampedArray(400) } });
    s.a.schedule();
    await vi.waitFor(() => expect(s.saved).toHaveLength(2));
    expect(s.persist).toHaveBeenCalledTimes(1);
  });

  it('saves a change after a short pause, once, and says the tab saved it', async () => {
    const s = setup();
    s.a.schedule();
    s.a.schedule();
    expect(s.a.unsaved).toBe(true);
    await vi.waitFor(() => expect(s.saved).toHaveLength(1));
    expect(s.a.unsaved).toBe(false);
    expect(JSON.parse(s.saved[0].recipe).image.src).toBe('a.png');
    expect(s.posted).toEqual([{ type: 'saved', tab: 'me', savedAt: 1000 }]);
  });

  it('another tab’s save pauses saving here until the person chooses; keeping this tab’s version saves it', async () => {
    const s = setup();
    s.fromOtherTab({ type: 'saved', tab: 'other', savedAt: 5 });
    expect(s.a.conflict).toBe(true);
    expect(s.notices.at(-1)!.actions).toEqual(['Open the other tab’s version', 'Keep this tab’s version']);
    await s.a.save();
    expect(s.store.save).not.toHaveBeenCalled();
    await s.a.save(true);
    expect(s.saved).toHaveLength(1);
    expect(s.a.conflict).toBe(false);
    expect(s.notices.at(-1)!.text).toBe('Saved this tab’s version.');
    // Our own echo is no conflict.
    s.fromOtherTab({ type: 'saved', tab: 'me', savedAt: 9999 });
    expect(s.a.conflict).toBe(false);
  });

  it('a save the store finds overtaken by another tab is a conflict, and writes nothing', async () => {
    const s = setup({ outcome: 'conflict' });
    await s.a.save();
    expect(s.saved).toHaveLength(0);
    expect(s.a.conflict).toBe(true);
    expect(s.a.lastSavedAt).toBeNull();
  });

  it('a save already encoding its photo when the project is forgotten never writes it back', async () => {
    let release: (b: Blob) => void = () => {};
    const s = setup({ encode: () => new Promise<Blob>((r) => (release = r)) });
    s.a.schedule();
    const saving = s.a.save();
    await s.a.forget(async () => {});
    release(new Blob(['png']));
    await saving;
    await new Promise((r) => setTimeout(r, 20));
    expect(s.store.save).not.toHaveBeenCalled();
    expect(s.store.forgetAll).toHaveBeenCalledOnce();
    expect(s.a.unsaved).toBe(false);
    expect(s.posted).toContainEqual({ type: 'forgotten', tab: 'me' });
  });

  it('when deleting fails, the save it dropped is still owed', async () => {
    const s = setup();
    s.store.forgetAll.mockRejectedValueOnce(new Error('blocked'));
    s.a.schedule();
    await expect(s.a.forget(async () => {})).rejects.toThrow('blocked');
    await vi.waitFor(() => expect(s.saved).toHaveLength(1));
  });

  it('says once that saving fails, offers the recipe, and says when it works again', async () => {
    const s = setup();
    s.store.save.mockRejectedValueOnce(new Error('disk on fire')).mockRejectedValueOnce(new Error('again'));
    await s.a.save();
    await s.a.save();
    expect(s.notices).toHaveLength(1);
    expect(s.notices[0]).toMatchObject({ text: expect.stringContaining('disk on fire'), actions: ['Download recipe'] });
    await s.a.save();
    expect(s.notices.at(-1)!.text).toBe('Saving works again.');
  });

  it('after a failed first read, saves nothing over a project it could not read; the person chooses', async () => {
    const s = setup();
    s.a.unread = true;
    const theirs = { recipe: '{}', photo: new Blob(), photoName: 'old.png', savedAt: 5, tab: 'earlier' };
    s.store.load.mockRejectedValueOnce(new Error('still failing')).mockResolvedValue(theirs);
    await s.a.save();
    await s.a.save();
    await s.a.save();
    expect(s.store.save).not.toHaveBeenCalled();
    // Not a conflict with another tab: the question is about the project it could not read.
    expect(s.a.conflict).toBe(false);
    const ask = s.notices.at(-1)!;
    expect(ask.text).toContain('does not save over it');
    expect(ask.actions).toEqual(['Open the saved project', 'Keep this one (the saved project is kept aside)']);
    expect(s.notices.filter((n) => n.actions.includes('Open the saved project'))).toHaveLength(1);
  });

  it('keeping this tab’s project sets the saved one aside first, then saves', async () => {
    const s = setup();
    s.a.unread = true;
    s.store.load.mockResolvedValue({ recipe: '{}', photo: new Blob(), photoName: 'old.png', savedAt: 5, tab: 'earlier' });
    await s.a.save();
    const order: string[] = [];
    s.store.setAside.mockImplementation(async () => void order.push('aside'));
    s.store.save.mockImplementation(async (p: SavedProject) => {
      order.push('save');
      s.saved.push(p);
      return 'saved' as const;
    });
    s.notices.at(-1)!.run['Keep this one (the saved project is kept aside)']();
    await vi.waitFor(() => expect(order).toEqual(['aside', 'save']));
    expect(s.a.unread).toBe(false);
  });

  it('after a failed first read, an empty storage is saved into as usual', async () => {
    const s = setup();
    s.a.unread = true;
    await s.a.save();
    expect(s.saved).toHaveLength(1);
    expect(s.a.unread).toBe(false);
  });
});
