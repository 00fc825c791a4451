// The camera, for puppeteering: opening the front camera, saying clearly why it would not
// open, and turning it off (every track stopped, so the camera's light goes off). The
// stream never leaves the page: frames go to the face model's worker as ImageBitmaps, and
// only landmark positions come back.
import { FacewarpError } from '../errors.ts';

type MediaNav = { mediaDevices?: { getUserMedia?: (c: MediaStreamConstraints) => Promise<MediaStream> } };

/** Why this page cannot have a camera, or null when it can. */
export function cameraMissing(nav: MediaNav = navigator as MediaNav, secure = globalThis.isSecureContext): string | null {
  if (nav.mediaDevices?.getUserMedia) return null;
  if (secure === false) return 'The camera works only on a secure page (https, or this computer’s own address): this page was opened over plain http.';
  return 'This browser gives pages no camera (it has no getUserMedia).';
}

/** The project's words for what getUserMedia refused. */
export function cameraError(e: unknown): FacewarpError {
  const name = (e as { name?: string } | null)?.name ?? '';
  switch (name) {
    case 'NotAllowedError':
    case 'SecurityError':
    case 'PermissionDeniedError':
      return new FacewarpError('CAMERA_DENIED', 'the camera was not allowed. To use it, allow the camera for this site (the camera icon in the address bar, or the site’s settings), then press Use camera again. Nothing leaves this device: only the face’s positions are read from the frames.');
    case 'NotFoundError':
    case 'DevicesNotFoundError':
    case 'OverconstrainedError':
      return new FacewarpError('NO_CAMERA', 'no camera was found on this device. Connect one (or allow this browser to see it), then press Use camera again.');
    case 'NotReadableError':
    case 'TrackStartError':
    case 'AbortError':
      return new FacewarpError('CAMERA_BUSY', 'the camera could not start: another app or tab may be using it. Close that one, then press Use camera again.');
    default:
      return new FacewarpError('CAMERA_FAILED', `the camera could not start (${name || (e instanceof Error ? e.message : String(e))}).`);
  }
}

/** The front camera at a webcam's size (portrait on a phone: the browser turns it). */
export async function openCamera(nav: MediaNav = navigator as MediaNav): Promise<MediaStream> {
  const missing = cameraMissing(nav);
  if (missing) throw new FacewarpError('CAMERA_UNSUPPORTED', missing);
  try {
    return await nav.mediaDevices!.getUserMedia!({ audio: false, video: { facingMode: 'user', width: { ideal: 640 }, height: { ideal: 480 }, frameRate: { ideal: 30 } } });
  } catch (e) {
    throw cameraError(e);
  }
}

/** Every track stopped: the camera turns off. */
export function closeCamera(stream: MediaStream | null): void {
  for (const t of stream?.getTracks() ?? []) t.stop();
}
