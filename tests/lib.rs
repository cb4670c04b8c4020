//! End-to-end tests of ductus across crates and the `ductus` binary live in `end_to_end/`.
