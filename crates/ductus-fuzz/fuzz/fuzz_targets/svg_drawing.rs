//! libFuzzer on [`ductus_fuzz::svg_drawing`].
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| ductus_fuzz::svg_drawing(data));
