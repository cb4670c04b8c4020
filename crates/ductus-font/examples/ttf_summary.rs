//! Reads a TrueType/OpenType font and prints what ductus sees in it, with the time taken.
//!
//! ```sh
//! cargo run --release -p ductus-font --example ttf_summary -- FONT [wght=700 ...] [--kern AV,To]
//! ```

use std::time::Instant;

use ductus_font::ttf::{self, Options};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: ttf_summary FONT [tag=value ...] [--kern AV,To]")?;
    let mut options = Options::default();
    let mut pairs = Vec::new();
    while let Some(arg) = args.next() {
        if arg == "--kern" {
            pairs.extend(
                args.next()
                    .unwrap_or_default()
                    .split(',')
                    .map(str::to_owned),
            );
        } else if let Some((tag, value)) = arg.split_once('=') {
            options.variations.push((tag.to_owned(), value.parse()?));
        }
    }
    let data = std::fs::read(&path)?;
    let start = Instant::now();
    let font = ttf::read(&data, &options)?;
    let elapsed = start.elapsed();
    let paths: usize = font.glyphs.values().map(|g| g.paths.len()).sum();
    let open = font
        .glyphs
        .values()
        .flat_map(|g| &g.paths)
        .filter(|p| p.elements().last() != Some(&kurbo::PathEl::ClosePath))
        .count();
    println!("{path}: {}", font.name);
    println!("  read in {:.1} ms", elapsed.as_secs_f64() * 1e3);
    println!("  {:?}", font.metrics);
    println!(
        "  {} glyphs, {paths} paths ({open} open), {} kerning pairs",
        font.glyphs.len(),
        font.kerning.len()
    );
    for pair in pairs {
        let mut chars = pair.chars();
        if let (Some(l), Some(r)) = (chars.next(), chars.next()) {
            println!("  kern {l}{r} = {}", font.kerning(l, r));
        }
    }
    Ok(())
}
