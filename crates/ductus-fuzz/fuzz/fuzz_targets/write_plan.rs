//! libFuzzer on [`ductus_fuzz::write_plan`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ductus_fuzz::write_plan(data));
