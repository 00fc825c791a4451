// Save bytes as a file the browser downloads.

export function download(name: string, type: string, bytes: ArrayBuffer | Blob): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(bytes instanceof Blob ? bytes : new Blob([bytes], { type }));
  a.download = name;
  document.body.appendChild(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 5000);
}

/** A file name's base, without its extension ("astronaut" for "astronaut.png"). */
export function baseName(name: string, fallback = 'facewarp'): string {
  return name.replace(/\.[^.]+$/, '') || fallback;
}
