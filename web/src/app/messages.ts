// What the app says to the person: the alert (an error, with its code), the notice above
// the workspace (optionally with buttons that act on it), the status line, and the one
// confirmation dialog. Every panel speaks through this; none writes these elements itself.
import { codeOf, messageOf } from '../errors.ts';

export interface NoticeAction {
  label: string;
  run: () => void;
}

export class Messages {
  private readonly alert: HTMLElement;
  private readonly noticeEl: HTMLElement;
  private readonly statusEl: HTMLElement;
  private readonly confirmDialog: HTMLDialogElement;
  /** Whether the alert shows a render error (cleared by the next good frame). */
  private renderError = false;
  /** What the status line says when nothing else is going on. */
  idle: () => string = () => '';

  constructor(doc: Document) {
    const $ = (id: string) => doc.getElementById(id)!;
    this.alert = $('alert');
    this.noticeEl = $('notice');
    this.statusEl = $('status');
    this.confirmDialog = $('confirm') as HTMLDialogElement;
  }

  /** Show an error: its message (capitalised), after `prefix`, with its code. */
  error(e: unknown, prefix = ''): void {
    const msg = messageOf(e);
    const c = codeOf(e);
    this.alert.textContent = `${prefix}${msg.charAt(0).toUpperCase()}${msg.slice(1)}${c ? ` (${c})` : ''}`;
    this.alert.hidden = false;
    this.renderError = false;
  }

  /** An error from rendering: cleared by the next frame that renders. */
  renderFailed(e: unknown): void {
    this.error(e);
    this.renderError = true;
  }

  rendered(): void {
    if (this.renderError) this.clearError();
  }

  clearError(): void {
    this.alert.hidden = true;
    this.alert.textContent = '';
    this.renderError = false;
  }

  /** A message above the workspace, optionally with buttons that act on it; null hides it. */
  notice(text: string | null, actions: NoticeAction[] = []): void {
    this.noticeEl.hidden = !text;
    this.noticeEl.textContent = text ?? '';
    for (const a of actions) {
      const b = this.noticeEl.ownerDocument.createElement('button');
      b.type = 'button';
      b.textContent = a.label;
      b.addEventListener('click', a.run);
      this.noticeEl.append(' ', b);
    }
  }

  /** The status line; without text, what it says when idle. */
  status(text?: string): void {
    this.statusEl.textContent = text ?? this.idle();
  }

  /** Ask before something that discards work; resolves to whether the person agreed. */
  confirm(text: string, ok = 'Discard'): Promise<boolean> {
    const d = this.confirmDialog;
    d.querySelector('#confirm-text')!.textContent = text;
    d.querySelector('#confirm-ok')!.textContent = ok;
    d.showModal();
    return new Promise((resolve) => {
      d.addEventListener('close', () => resolve(d.returnValue === 'ok'), { once: true });
    });
  }
}
