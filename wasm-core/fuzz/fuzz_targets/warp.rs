//! Fuzz the warp entry points (the case itself is in ../warp_case.rs, shared with the
//! regression tests).
#![no_main]
use libfuzzer_sys::fuzz_target;

#[path = "../warp_case.rs"]
mod warp_case;

fuzz_target!(|input: warp_case::Input| warp_case::run(&input));
