// The CLI's one error shape, as the app's (web/src/errors.ts): a stable `code` and a
// message in the project's words. The core's errors carry the same fields.

export class CliError extends Error {
  /** @param {string} code @param {string} message */
  constructor(code, message) {
    super(message);
    this.code = code;
  }
}
