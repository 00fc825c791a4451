// Autosave to IndexedDB: the current project (recipe JSON + the working-size photo as a
// lossless PNG). If IndexedDB is missing or fails, the app keeps working and says so.

export interface SavedProject {
  recipe: string;
  photo: Blob;
  photoName: string;
  savedAt: number;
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

function tx<T>(mode: IDBTransactionMode, run: (s: IDBObjectStore) => IDBRequest<T>): Promise<T> {
  return open().then(
    (db) =>
      new Promise<T>((resolve, reject) => {
        const t = db.transaction(STORE, mode);
        const r = run(t.objectStore(STORE));
        t.oncomplete = () => {
          db.close();
          resolve(r.result);
        };
        t.onerror = t.onabort = () => {
          db.close();
          reject(t.error ?? r.error ?? new Error('IndexedDB transaction failed'));
        };
      }),
  );
}

export function saveProject(p: SavedProject): Promise<void> {
  return tx('readwrite', (s) => s.put(p, KEY)).then(() => undefined);
}

export async function loadProject(): Promise<SavedProject | null> {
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
