declare module '*/pkg/wasm-inline.js' {
  const base64: string;
  export default base64;
}
declare module '*/worker/pkg-worker-inline.js' {
  const code: string;
  export default code;
}
