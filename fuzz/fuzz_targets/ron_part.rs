#![no_main]
//! Fuzz target: `pushplan::fuzzing::ron_part` (see its docs for the command).

libfuzzer_sys::fuzz_target!(|data: &[u8]| pushplan::fuzzing::ron_part(data));
