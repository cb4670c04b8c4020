//! libFuzzer on [`ductus_fuzz::svg_font`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ductus_fuzz::svg_font(data));
