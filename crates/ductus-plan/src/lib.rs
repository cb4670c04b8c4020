//! Motor plans: the glyph-set model, its JSON format, stroke → plan fitting.
