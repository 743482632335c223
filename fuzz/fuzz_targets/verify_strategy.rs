#![no_main]
//! Fuzz target: `pushplan::fuzzing::verify_strategy` (see its docs for the command).

libfuzzer_sys::fuzz_target!(|data: &[u8]| pushplan::fuzzing::verify_strategy(data));
