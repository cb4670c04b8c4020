//! libFuzzer on [`ductus_fuzz::text`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ductus_fuzz::text(data));
