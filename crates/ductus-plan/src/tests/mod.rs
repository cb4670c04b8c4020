//! Tests of plans against real glyph sources and of the format against bad documents.

mod corpus;
mod fidelity;
mod figure;
mod format;
mod layout;
mod motion;
mod no_panic;
mod word;
mod writer;
