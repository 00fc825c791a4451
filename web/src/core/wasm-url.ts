// The URL of the .wasm file as the app's build emits it (hashed, beside the JS).
import wasmUrl from './pkg/facewarp_core_bg.wasm?url';

export default wasmUrl;
