// The autosave policy: a committed change is saved after a short pause (and at once when
// the tab is hidden or closed); another tab's save pauses saving here until the person
// chooses; a save that began before "Forget" never writes the forgotten project back.
// Storage, the photo encoder, the tab channel and what the person is told come in from
// outside, so the policy is tested without a browser.
import type { SavedProject } from '../storage/idb.ts';
import type { NoticeAction } from './messages.ts';
import type { Photo, Project } from './editor.ts';

export interface AutosaveStore {
  save(p: SavedProject, known: number | null, force: boolean): Promise<'saved' | 'conflict'>;
  /** The saved project, or null when there is none (throws when storage cannot be read). */
  load(): Promise<SavedProject | null>;
  /** Keep the saved project aside (never overwritten) and free its place. */
  setAside(): Promise<void>;
  forgetAll(): Promise<void>;
  isQuotaError(e: unknown): boolean;
}

/** What a BroadcastChannel offers (null where there is none). */
export interface TabChannel {
  postMessage(m: unknown): void;
  addEventListener(type: 'message', fn: (e: MessageEvent) => void): void;
}

export interface AutosaveDeps {
  store: AutosaveStore;
  channel: TabChannel | null;
  /** The project to save now. */
  project: () => Project;
  /** The photo as a PNG (cached on the photo). */
  encode: (p: Photo) => Promise<Blob>;
  notice: (text: string, actions?: NoticeAction[]) => void;
  /** "Open the other tab's version". */
  reload: () => void;
  /** "Download recipe", offered when saving fails. */
  download: () => void;
  delayMs?: number;
  now?: () => number;
  tab?: string;
  /** Ask the browser to keep this site's storage (not evict it under pressure): once,
   * after the first save of a person's edit. */
  persist?: () => Promise<unknown>;
}

export class Autosave {
  /** This page load's id in saved records. */
  readonly tab: string;
  /** The `savedAt` of the record this tab last read or wrote. */
  lastSavedAt: number | null = null;
  /** Another tab saved this project: autosave stops until the person chooses. */
  conflict = false;
  /** A committed change not yet stored (what the close warning is about). */
  unsaved = false;
  /** Saving failed (told once, until it works again). */
  broken = false;
  private askedToPersist = false;
  /**
   * The saved project could not be read at start (storage failed), so this tab does not
   * know what it would overwrite: nothing is saved until storage has been read and either
   * holds no project or the person has chosen what to do with the one it holds.
   */
  unread = false;
  /** The saved project turned up after all; saving waits for the person's choice. */
  private holding = false;
  /** Set while the project is being forgotten: nothing of it may be saved meanwhile. */
  private forgetting = false;
  /** Counts "Forget"s: a save that began before one must not write the forgotten project back. */
  private forgotten = 0;
  private timer: ReturnType<typeof setTimeout> | undefined;
  private flushing: Promise<void> | null = null;
  private readonly now: () => number;

  constructor(private readonly deps: AutosaveDeps) {
    this.tab = deps.tab ?? Math.random().toString(36).slice(2) + Date.now().toString(36);
    this.now = deps.now ?? Date.now;
    deps.channel?.addEventListener('message', (e: MessageEvent) => {
      const m = e.data as { type?: string; tab?: string; savedAt?: number };
      if (m?.type === 'saved' && m.tab !== this.tab && typeof m.savedAt === 'number' && m.savedAt > (this.lastSavedAt ?? -1)) this.showConflict();
      if (m?.type === 'forgotten' && m.tab !== this.tab) {
        this.conflict = true;
        deps.notice('This project was forgotten in another tab; this tab no longer saves it.', [{ label: 'Save it here again', run: () => void this.save(true) }]);
      }
    });
  }

  /** A committed change: counts as unsaved from now, saved after a short pause. */
  schedule(): void {
    this.unsaved = true;
    clearTimeout(this.timer);
    this.timer = setTimeout(() => void this.save(), this.deps.delayMs ?? 300);
  }

  private showConflict(): void {
    this.conflict = true;
    this.deps.notice('This project was changed in another tab. Saving here is paused so neither tab overwrites the other.', [
      { label: 'Open the other tab’s version', run: () => this.deps.reload() },
      { label: 'Keep this tab’s version', run: () => void this.save(true) },
    ]);
  }

  /**
   * Storage could not be read at start: read it now. True when saving may go ahead (it holds
   * no project); otherwise the saved project is kept, and the person asked what to do.
   */
  private async readFirst(): Promise<boolean> {
    if (this.holding) return false;
    let saved: SavedProject | null;
    try {
      saved = await this.deps.store.load();
    } catch (e) {
      this.failed(e);
      return false;
    }
    if (!saved) {
      this.unread = false;
      return true;
    }
    this.holding = true;
    this.deps.notice('A project saved in this browser earlier can be read again. This tab opened the sample instead, and does not save over it.', [
      { label: 'Open the saved project', run: () => this.deps.reload() },
      {
        label: 'Keep this one (the saved project is kept aside)',
        run: () => void this.deps.store.setAside().then(() => {
          this.holding = false;
          this.unread = false;
          return this.save(true);
        }, (e: unknown) => this.failed(e)),
      },
    ]);
    return false;
  }

  private failed(e: unknown): void {
    if (!this.broken) {
      const why = this.deps.store.isQuotaError(e) ? 'the browser’s storage for this site is full' : e instanceof Error ? e.message : String(e);
      this.deps.notice(`Your work is not being saved in this browser (${why}). Download the recipe to keep it.`, [{ label: 'Download recipe', run: () => this.deps.download() }]);
    }
    this.broken = true;
  }

  /** Save now (unless paused by a conflict; `force` overrides it). */
  async save(force = false): Promise<void> {
    if ((this.conflict && !force) || this.forgetting) return;
    if (this.unread && !(await this.readFirst())) return;
    const { doc: d, photo, photo2 } = this.deps.project();
    const savedAt = Math.max(this.now(), (this.lastSavedAt ?? 0) + 1);
    const generation = this.forgotten;
    try {
      const png = await this.deps.encode(photo);
      const second = photo2 && d.morph ? { photo2: await this.deps.encode(photo2), photo2Name: photo2.name } : {};
      // Encoding the photo takes a while; the project may have been forgotten meanwhile.
      if (generation !== this.forgotten) return;
      const outcome = await this.deps.store.save(
        { recipe: JSON.stringify({ ...d, image: { ...d.image, src: photo.name } }), photo: png, photoName: photo.name, ...second, savedAt, tab: this.tab },
        this.lastSavedAt,
        force,
      );
      if (outcome === 'conflict') {
        this.showConflict();
        return;
      }
      this.lastSavedAt = savedAt;
      this.deps.channel?.postMessage({ type: 'saved', tab: this.tab, savedAt });
      if (!this.askedToPersist && this.deps.persist) {
        this.askedToPersist = true;
        void this.deps.persist().catch(() => {});
      }
      if (this.deps.project().doc === d) this.unsaved = false;
      if (this.broken || this.conflict) this.deps.notice(this.conflict ? 'Saved this tab’s version.' : 'Saving works again.');
      this.broken = false;
      this.conflict = false;
    } catch (e) {
      this.failed(e);
    }
  }

  /** Save at once (the tab is hidden or closing); a second call finds the first under way. */
  flush(): Promise<void> | null {
    if (!this.unsaved || this.flushing) return this.flushing;
    clearTimeout(this.timer);
    this.flushing = this.save().finally(() => (this.flushing = null));
    return this.flushing;
  }

  /** Warn on close only while something committed is not yet saved; save at once when the
   * tab is hidden (closing, switching away on a phone) or the page goes. */
  watch(win: Window, doc: Document): void {
    win.addEventListener('beforeunload', (e) => {
      if (!this.unsaved) return;
      e.preventDefault();
      e.returnValue = ''; // older browsers need both
    });
    win.addEventListener('pagehide', () => void this.flush());
    doc.addEventListener('visibilitychange', () => { if (doc.visibilityState === 'hidden') void this.flush(); });
  }

  /**
   * Delete everything stored, then `reopen` (the sample). Nothing of the old project is
   * saved meanwhile, not even by a save already encoding its photo. Rejects (with nothing
   * deleted) if storage refuses; a save this dropped is then still owed.
   */
  async forget(reopen: () => Promise<void>): Promise<void> {
    clearTimeout(this.timer);
    this.forgetting = true;
    this.forgotten += 1;
    try {
      await this.deps.store.forgetAll();
    } catch (e) {
      this.forgetting = false;
      if (this.unsaved) this.schedule();
      throw e;
    }
    this.deps.channel?.postMessage({ type: 'forgotten', tab: this.tab });
    try {
      await reopen();
    } finally {
      this.forgetting = false;
    }
    this.lastSavedAt = null;
    this.unsaved = false;
    this.unread = false;
    this.holding = false;
  }
}
