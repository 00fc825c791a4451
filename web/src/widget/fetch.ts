// Reading a widget's photos (recognised and decoded as the app does, kept to decode again at
// another size), and fetching what it shows (`fetchWatched`: the recipe's file too, in
// inputs.ts). Every failure is a FacewarpError with a code.
import { codeOf, FacewarpError } from '../errors.ts';
import { fittedSize, loadPhoto, readHead, readSize, sniff } from '../photo/decode.ts';
import { frameSize, naturalOf, shownWidth, type Size } from './size.ts';

/** Photos are decoded to at most this long side (a widget is seldom bigger on screen);
 * frames are drawn at the widget's size on the screen when that is smaller (`size.ts`). */
const MAX_SIDE = 1024;

export const short = (u: string) => (u.length > 80 ? `${u.slice(0, 77)}…` : u);

/**
 * `fetch`, telling a refusal by the host page's Content-Security-Policy apart from other
 * failures: the browser reports the violation (and its directive) as an event, which is
 * turned into a CSP_BLOCKED error naming the directive to allow.
 */
export async function fetchWatched(url: string, what: 'photo' | 'recipe'): Promise<Response> {
  const seen: SecurityPolicyViolationEvent[] = [];
  const onViolation = (e: SecurityPolicyViolationEvent) => seen.push(e);
  document.addEventListener('securitypolicyviolation', onViolation);
  try {
    return await fetch(url, { credentials: 'same-origin' });
  } catch (e) {
    // The violation event is queued as a task of its own: give it a moment to arrive.
    await new Promise((r) => setTimeout(r, 50));
    const v = seen.find((x) => x.blockedURI === 'data' ? url.startsWith('data:') : url.startsWith(x.blockedURI) || x.blockedURI === new URL(url, document.baseURI).origin);
    if (v) {
      const directive = v.effectiveDirective || v.violatedDirective;
      const source = url.startsWith('data:') ? 'data:' : new URL(url, document.baseURI).origin;
      throw new FacewarpError('CSP_BLOCKED', `the ${what} ${short(url)} is blocked by this page's Content-Security-Policy: its ${directive} directive must allow ${source}`);
    }
    throw e;
  } finally {
    document.removeEventListener('securitypolicyviolation', onViolation);
  }
}

/** Decodes a photo file off the host page's thread: the widgets' worker (`RenderClient`). */
export interface Decoder {
  decode(file: Blob, name: string, maxSide: number): Promise<ImageData>;
}

/** A photo's file as fetched, decoded at the widget's size (`decodeToFit`), and its size. */
export type FittedPhoto = { file: PhotoFile; photo: ImageData; natural: Size };

/** A photo's file as fetched, kept while its widget is on the page: decoded again at
 * another size when the widget's size on the screen changes (`size.ts`). */
export interface PhotoFile {
  url: string;
  name: string;
  blob: Blob;
}

/** The photo's file at `url`: every failure to get it said with its code. */
export async function fetchPhoto(url: string): Promise<PhotoFile> {
  let res: Response;
  try {
    res = await fetchWatched(url, 'photo');
  } catch (e) {
    if (codeOf(e)) throw e;
    // Did it fail because of CORS? Then the server answers a no-cors request (opaquely).
    const cross = new URL(url, document.baseURI).origin !== location.origin && !/^(data|blob):/.test(url);
    const reachable = cross && (await fetch(url, { mode: 'no-cors', credentials: 'omit' }).then(() => true, () => false));
    if (reachable) throw new FacewarpError('CORS_BLOCKED', `the photo ${short(url)} is on another site that does not allow reading it (no CORS header)`);
    throw new FacewarpError('IMAGE_LOAD_FAILED', `the photo ${short(url)} could not be fetched`);
  }
  if (!res.ok) throw new FacewarpError('IMAGE_LOAD_FAILED', `the photo ${short(url)} answered HTTP ${res.status}`);
  const name = decodeURIComponent(new URL(url, document.baseURI).pathname.split('/').pop() || 'photo');
  try {
    return { url, name, blob: await res.blob() };
  } catch {
    throw new FacewarpError('IMAGE_LOAD_FAILED', `the photo ${short(url)} could not be fetched`);
  }
}

/** A photo file recognised and decoded as the app does (photo/decode.ts), its long side at
 * most `maxSide`: SVG and non-images refused, header sizes checked before decoding, EXIF
 * orientation applied. By `decode` (in the widgets' worker, so a big photo never holds up
 * the host page) where it can; on the page where that worker cannot (no OffscreenCanvas
 * there, or it stopped). */
export async function decodePhoto(file: PhotoFile, decode?: Decoder, maxSide = MAX_SIDE): Promise<ImageData> {
  try {
    if (decode) {
      try {
        return await decode.decode(file.blob, file.name, maxSide);
      } catch (e) {
        // The photo's own faults (not an image, too big, damaged) are said as they are.
        const code = codeOf(e);
        if (code !== 'WORKER_ERROR' && code !== 'WORKER_FAILED' && code !== 'ENGINE_CRASHED') throw e;
      }
    }
    const p = await loadPhoto(file.blob, file.name, maxSide);
    return new ImageData(p.data, p.width, p.height);
  } catch (e) {
    if (codeOf(e)) throw e;
    throw new FacewarpError('IMAGE_LOAD_FAILED', `the photo ${short(file.url)} could not be decoded`);
  }
}

/** The long side to decode a photo of `photo`'s shape at so that it comes out `width` wide. */
function sideFor(photo: { width: number; height: number }, width: number): number {
  return Math.round((width * Math.max(photo.width, photo.height)) / photo.width);
}

/** The size `decodePhoto` gives `file` at most (`MAX_SIDE`), from its header, before
 * anything is decoded: null where the file does not say. (Before EXIF orientation: a JPEG
 * the camera turned decodes the other way round.) */
export async function headerShape(file: PhotoFile): Promise<{ width: number; height: number } | null> {
  try {
    const head = await readHead(file.blob);
    const size = await readSize(file.blob, head, sniff(head));
    return size && size.width > 0 && size.height > 0 ? fittedSize(size, MAX_SIDE) : null;
  } catch {
    return null;
  }
}

/**
 * `file` decoded at the size its widget's `canvas` shows at on the screen where its header
 * says its size (`reserve` hears that size first, so the widget takes its place on the page
 * before anything is decoded), else at the most; and the photo's size as decoded at most.
 */
export async function decodeToFit(file: PhotoFile, canvas: HTMLCanvasElement, reserve: (shape: Size) => void, decode?: Decoder): Promise<{ photo: ImageData; natural: Size }> {
  const shape = await headerShape(file);
  if (shape) reserve(shape);
  return decodeSized(file, shape, (natural) => frameSize(natural, shownWidth(canvas))?.width ?? natural.width, decode);
}

/** `file` decoded `widthFor(its size)` wide, its size as decoded at most (`shape`, from its
 * header; null where the header does not say: then decoded whole first), and that size.
 * Decoded again the right way round where its EXIF orientation turned it. */
async function decodeSized(file: PhotoFile, shape: Size | null, widthFor: (natural: Size) => number, decode?: Decoder): Promise<{ photo: ImageData; natural: Size }> {
  if (!shape) {
    const whole = await decodePhoto(file, decode);
    const natural = { width: whole.width, height: whole.height };
    const width = widthFor(natural);
    return { photo: width === whole.width ? whole : await decodeWidth(file, natural, width, decode), natural };
  }
  const photo = await decodeWidth(file, shape, widthFor(shape), decode);
  const natural = naturalOf(shape, photo);
  return { photo: natural === shape ? photo : await decodeWidth(file, natural, widthFor(natural), decode), natural };
}

/** The width of a second photo of size `n2` at the share of its own size that `width` is of
 * the first photo's (`natural`). */
function shareOf(n2: Size, width: number, natural: Size): number {
  return Math.max(1, Math.round((n2.width * width) / natural.width));
}

/** `file`, a photo of `shape` (as decoded at most), decoded `width` wide. */
function decodeWidth(file: PhotoFile, shape: { width: number; height: number }, width: number, decode?: Decoder): Promise<ImageData> {
  return decodePhoto(file, decode, sideFor(shape, width));
}

/** A widget's photo and a morph's second photo as files, kept while the widget is on the
 * page, with their sizes as decoded at most (`MAX_SIDE`): decoded again at another width
 * when the widget's size on the screen changes (size.ts). */
export class WidgetPhotos {
  constructor(
    private readonly photo: PhotoFile,
    /** The photo's size decoded at most. */
    readonly natural: { width: number; height: number },
    private readonly photo2: PhotoFile | null,
    private readonly natural2: { width: number; height: number } | null,
  ) {}

  /**
   * The photos of a widget, `photo` decoded `first` (its size at most `natural`), and each at
   * `width` (the first decoding where it is that wide). A morph's second photo is decoded
   * once, at the same share of its own size, that size read from its header (decoded whole
   * first only where the header does not say; again the right way round where its EXIF
   * orientation turned it). (It was decoded whole, then again at its share: twice for every
   * morph shown smaller than its photos.)
   */
  static async open(photo: PhotoFile, natural: Size, first: ImageData, photo2: PhotoFile | null, width: number, decode?: Decoder): Promise<{ files: WidgetPhotos; photos: [ImageData, ImageData | null] }> {
    const secondFit = async (file: PhotoFile) => decodeSized(file, await headerShape(file), (n2) => shareOf(n2, width, natural), decode);
    const [one, two] = await Promise.all([first.width === width ? first : decodeWidth(photo, natural, width, decode), photo2 ? secondFit(photo2) : null]);
    return { files: new WidgetPhotos(photo, natural, photo2, two?.natural ?? null), photos: [one, two?.photo ?? null] };
  }

  /** Both decoded `width` wide (the second photo at the same share of its own size). */
  at(width: number, decode?: Decoder): Promise<[ImageData, ImageData | null]> {
    return Promise.all([decodeWidth(this.photo, this.natural, width, decode), this.secondAt(width, decode)]);
  }

  /** The second photo (none: null) at its share (`shareOf`) of `width`. */
  private async secondAt(width: number, decode?: Decoder): Promise<ImageData | null> {
    const n2 = this.natural2;
    if (!this.photo2 || !n2) return null;
    return decodeWidth(this.photo2, n2, shareOf(n2, width, this.natural), decode);
  }
}
