// Save bytes as a file the browser downloads.

export function download(name: string, type: string, bytes: ArrayBuffer | Blob): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(bytes instanceof Blob ? bytes : new Blob([bytes], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  // The URL stays a minute: the browser reads it when the download starts, later than the
  // click on a busy machine with a big file (a 268 MB zip of frames), and a URL revoked
  // before that fails the download without a word. (The export panel keeps the last files
  // for Share anyway, so the memory is held either way.)
  setTimeout(() => URL.revokeObjectURL(a.href), 60_000);
}

/** A file name's base, without its extension ("astronaut" for "astronaut.png"). */
export function baseName(name: string, fallback = 'facewarp'): string {
  return name.replace(/\.[^.]+$/, '') || fallback;
}
