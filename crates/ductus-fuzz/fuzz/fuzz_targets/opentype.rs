//! libFuzzer on [`ductus_fuzz::opentype`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ductus_fuzz::opentype(data));
