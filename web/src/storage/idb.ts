// Autosave to IndexedDB: the current project (recipe JSON + the working-size photo as a
// lossless PNG). If IndexedDB is missing or fails, the app keeps working and says so.

export interface SavedProject {
  recipe: string;
  photo: Blob;
  photoName: string;
  /** A morph's second photo (the recipe's `morph` section holds its anchors). */
  photo2?: Blob;
  photo2Name?: string;
  savedAt: number;
  /** Which tab wrote it (random per page load), so two tabs do not silently overwrite each other. */
  tab?: string;
}

const DB = 'facewarp';
const STORE = 'projects';
const KEY = 'current';

function open(): Promise<IDBDatabase> {
  return new Promise((resolve, reject) => {
    if (typeof indexedDB === 'undefined') {
      reject(new Error('this browser offers no IndexedDB'));
      return;
    }
    const req = indexedDB.open(DB, 1);
    req.onupgradeneeded = () => req.result.createObjectStore(STORE);
    req.onsuccess = () => resolve(req.result);
    req.onerror = () => reject(req.error ?? new Error('IndexedDB could not be opened'));
    req.onblocked = () => reject(new Error('IndexedDB is blocked by another tab'));
  });
}

/**
 * One transaction on the store. `body` issues its requests and returns a function that
 * reads the answer once the transaction has committed; `fail` aborts with a given error.
 */
function transact<T>(mode: IDBTransactionMode, body: (s: IDBObjectStore, fail: (e: unknown) => void) => () => T): Promise<T> {
  return open().then(
    (db) =>
      new Promise<T>((resolve, reject) => {
        const t = db.transaction(STORE, mode);
        let failure: unknown = null;
        const answer = body(t.objectStore(STORE), (e) => {
          failure = e;
          t.abort();
        });
        t.oncomplete = () => {
          db.close();
          resolve(answer());
        };
        t.onerror = t.onabort = () => {
          db.close();
          reject(failure ?? t.error ?? new Error('IndexedDB transaction failed'));
        };
      }),
  );
}

function tx<T>(mode: IDBTransactionMode, run: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return transact(mode, (s) => {
    const r = run(s);
    return () => r.result;
  });
}

/**
 * Save `p` unless another tab saved after `known` (the `savedAt` this tab last read or
 * wrote): then nothing is written and the answer is "conflict". `force` overwrites anyway.
 * Read and write happen in one transaction.
 */
export function saveProject(p: SavedProject, known: number | null = null, force = false): Promise<'saved' | 'conflict'> {
  return transact('readwrite', (store, fail) => {
    let outcome: 'saved' | 'conflict' = 'saved';
    const get = store.get(KEY);
    get.onsuccess = () => {
      const cur = get.result as Partial<SavedProject> | undefined;
      const theirs = cur && typeof cur.savedAt === 'number' && cur.tab !== undefined && cur.tab !== p.tab && cur.savedAt > (known ?? -1);
      if (theirs && !force) outcome = 'conflict';
      else {
        try {
          store.put(p, KEY);
        } catch (e) {
          fail(e);
        }
      }
    };
    return () => outcome;
  });
}

/** Whether an error from saving means the browser's storage is full. */
export function isQuotaError(e: unknown): boolean {
  const name = (e as { name?: string } | null)?.name;
  return name === 'QuotaExceededError' || name === 'NS_ERROR_DOM_QUOTA_REACHED';
}

/** Delete everything this app stored in this browser (the project and any set-aside copies). */
export function forgetAll(): Promise<void> {
  return new Promise((resolve, reject) => {
    if (typeof indexedDB === 'undefined') {
      resolve();
      return;
    }
    const r = indexedDB.deleteDatabase(DB);
    r.onsuccess = () => resolve();
    r.onerror = () => reject(r.error ?? new Error('the saved project could not be deleted'));
    r.onblocked = () => resolve(); // deleted once other tabs close their connections
  });
}

/**
 * Whether this browser holds no database of this app (a first visit, or after Forget), asked
 * without opening one: opening creates it, which on a first visit takes a disk write before
 * the project can open (60–100 ms here). False where the browser cannot tell.
 */
async function noDatabase(): Promise<boolean> {
  try {
    const all = await indexedDB.databases?.();
    return Array.isArray(all) && !all.some((d) => d.name === DB);
  } catch {
    return false;
  }
}

export async function loadProject(): Promise<SavedProject | null> {
  if (typeof indexedDB !== 'undefined' && (await noDatabase())) return null;
  const v = await tx<unknown>('readonly', (s) => s.get(KEY));
  if (v === undefined) return null;
  const p = v as Partial<SavedProject>;
  if (typeof p.recipe !== 'string' || !(p.photo instanceof Blob)) throw new Error('the saved project is damaged');
  return p as SavedProject;
}

/** Move an unreadable saved project aside (kept, never overwritten), freeing the slot. */
export async function setAside(): Promise<void> {
  const raw = await tx<unknown>('readonly', (s) => s.get(KEY));
  if (raw === undefined) return;
  await tx('readwrite', (s) => s.put(raw, `aside-${Date.now()}`));
  await tx('readwrite', (s) => s.delete(KEY));
}
