//! libFuzzer on [`ductus_fuzz::jhf`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ductus_fuzz::jhf(data));
