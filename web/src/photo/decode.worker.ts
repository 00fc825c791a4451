// Decoding a photo off the page's thread: the same `loadPhoto` (sniff, header size, the
// browser's codecs, orientation, downscale), run here so that reading a big photo's pixels
// (drawing it, `getImageData`, the alpha scan: a tenth of a second and more on a slow
// machine) never holds up the page. The pixels come back transferred, not copied.
import { codeOf, messageOf } from '../errors.ts';
import { loadPhoto, type LoadedPhoto } from './decode.ts';

export interface DecodeRequest {
  id: number;
  file: Blob;
  name: string;
  workingSize: number;
}
export type DecodeReply = { id: number; photo: LoadedPhoto } | { id: number; error: { code: string; message: string } };

self.onmessage = async (ev: MessageEvent<DecodeRequest>) => {
  const { id, file, name, workingSize } = ev.data;
  const post = (r: DecodeReply, transfer: Transferable[] = []) => (self as unknown as Worker).postMessage(r, transfer);
  try {
    const photo = await loadPhoto(file, name, workingSize);
    post({ id, photo }, [photo.data.buffer]);
  } catch (e) {
    post({ id, error: { code: codeOf(e) ?? 'DECODE_FAILED', message: messageOf(e) } });
  }
};
