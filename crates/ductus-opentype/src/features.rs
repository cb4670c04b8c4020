//! The `GSUB` table: ligatures, contextual forms, alternates that cycle as the text runs, and
//! alternates on request.
//!
//! Lookups run in this order (a shaper applies the lookups of the features it turns on in
//! lookup order): `liga` replaces each sequence of [`Ligature`] components by its glyph; `calt`
//! then picks contextual forms ([`Contextual`]: one chained lookup whose subtables are the rules
//! in order, each with the glyph before and after as context), then turns the cycle below.
//!
//! A font of `K` alternates per character holds, for each, a *cycle* of glyphs
//! `[default, alt 1, …, alt K−1]`; position `i` in its cycle is a glyph's *index*.
//!
//! - `calt` (on by default in every shaper) is one chained contextual lookup of `K − 1`
//!   subtables: subtable `i` matches a default glyph preceded by any glyph of index `i` and
//!   replaces it by its alternate `i + 1` (a single substitution per index). Each glyph thus
//!   takes the index after its predecessor's, whatever the letters: "aaaaaa" runs through all
//!   `K` forms before it repeats, and so does every letter of a text. The shaper sees the
//!   substitutions already made to its left (the backtrack reads the output), so the index
//!   keeps counting along the line. Spaces are in the cycle too: browsers shape a text word by
//!   word (and cache the words) unless the space glyph takes part in a lookup, and only then
//!   can two copies of a word take different forms. A word of `n` letters and its space move
//!   the index by `n + 1`: the same word comes back in the same forms after `K / gcd(n + 1, K)`
//!   occurrences — never two in a row unless `n + 1` is a multiple of `K`.
//! - `salt` and `aalt` offer every alternate of a default glyph (one alternate substitution):
//!   a user picks a form by hand.
//! - No `rand`: HarfBuzz (and with it Chrome, Firefox, Android and LibreOffice) applies `rand`
//!   by default with a random choice, so a `rand` lookup would replace the default forms the
//!   cycle leaves (one glyph in `K`) by random ones — two neighbours could then share a form,
//!   and turning `calt` off would no longer give the plain forms. The cycle already varies
//!   every glyph.
//!
//! The script list names `DFLT` and `latn`, each with every feature in its default language
//! system.

use write_fonts::tables::gsub::{
    AlternateSet, AlternateSubst, Gsub, Ligature as TtLigature, LigatureSet, LigatureSubst,
    SingleSubst, SubstitutionChainContext, SubstitutionLookup, SubstitutionLookupList,
};
use write_fonts::tables::layout::{
    ChainedSequenceContext, CoverageTable, Feature, FeatureList, FeatureRecord, LangSys, Lookup,
    LookupFlag, Script, ScriptList, ScriptRecord, SequenceLookupRecord,
};
use write_fonts::types::{GlyphId16, Tag};

use write_fonts::tables::gpos::builders::{PairPosBuilder, ValueRecordBuilder};
use write_fonts::tables::gpos::{Gpos, PositionLookup, PositionLookupList};
use write_fonts::tables::layout::builders::Builder;
use write_fonts::tables::variations::ivs_builder::VariationStoreBuilder;

use crate::{Contextual, Error, Kern, Ligature, MAX_ALTERNATES, MAX_LIGATURE_COMPONENTS, Result};

/// Checks that `alternates` is a valid set of cycles over `glyphs` glyphs: equal lengths of 1
/// to [`MAX_ALTERNATES`], existing glyphs (not `.notdef`), each glyph in one cycle at most.
pub(crate) fn check(alternates: &[Vec<u16>], glyphs: usize) -> Result<()> {
    let error = |reason: String| Err(Error::Spec(reason));
    let Some(first) = alternates.first() else {
        return Ok(());
    };
    let k = first.len();
    if !(1..=MAX_ALTERNATES).contains(&k) {
        return error(format!(
            "a cycle of alternates holds 1 to {MAX_ALTERNATES} glyphs, found {k}"
        ));
    }
    let mut used = vec![false; glyphs];
    for cycle in alternates {
        if cycle.len() != k {
            return error(format!(
                "every cycle of alternates must have the same length: {k} and {}",
                cycle.len()
            ));
        }
        for &glyph in cycle {
            let i = usize::from(glyph);
            if i == 0 || i >= glyphs {
                return error(format!(
                    "glyph {glyph} in a cycle of alternates is .notdef or beyond the {glyphs} glyphs"
                ));
            }
            if std::mem::replace(&mut used[i], true) {
                return error(format!("glyph {glyph} is in two cycles of alternates"));
            }
        }
    }
    Ok(())
}

/// Checks the cycles' steps: each names the default glyph of a cycle, and steps by 1 to
/// `K − 1`.
pub(crate) fn check_steps(
    steps: &std::collections::BTreeMap<u16, u16>,
    alternates: &[Vec<u16>],
) -> Result<()> {
    let k = alternates.first().map_or(0, Vec::len);
    for (&glyph, &step) in steps {
        if !alternates.iter().any(|c| c[0] == glyph) {
            return Err(Error::Spec(format!(
                "glyph {glyph} has a step but is not the default of a cycle"
            )));
        }
        if !(1..k.max(2) as u16).contains(&step) {
            return Err(Error::Spec(format!(
                "the cycle of glyph {glyph} steps by {step}; 1 to K − 1 = {} are allowed",
                k.saturating_sub(1)
            )));
        }
    }
    Ok(())
}

/// Checks the contextual rules: existing glyphs (the substituted ones not `.notdef`), each
/// substituted once per rule, and at least one substitution per rule.
pub(crate) fn check_contextual(rules: &[Contextual], glyphs: usize) -> Result<()> {
    let error = |reason: String| Err(Error::Spec(reason));
    for (i, rule) in rules.iter().enumerate() {
        if rule.substitutions.is_empty() {
            return error(format!("contextual rule {i} substitutes nothing"));
        }
        let context = rule.after.iter().chain(&rule.before).flatten();
        let substituted = rule.substitutions.iter().flat_map(|(a, b)| [a, b]);
        if let Some(g) = context
            .chain(substituted)
            .find(|&&g| usize::from(g) >= glyphs)
        {
            return error(format!(
                "glyph {g} of contextual rule {i} is beyond the {glyphs} glyphs"
            ));
        }
        let mut keys: Vec<u16> = rule.substitutions.iter().map(|s| s.0).collect();
        keys.sort_unstable();
        if keys.first() == Some(&0) {
            return error(format!("contextual rule {i} substitutes .notdef"));
        }
        if keys.windows(2).any(|w| w[0] == w[1]) {
            return error(format!("contextual rule {i} substitutes a glyph twice"));
        }
        if [&rule.after, &rule.before]
            .iter()
            .any(|c| c.as_ref().is_some_and(Vec::is_empty))
        {
            return error(format!("contextual rule {i} has an empty context"));
        }
    }
    Ok(())
}

/// Checks the ligatures: 2 to [`MAX_LIGATURE_COMPONENTS`] existing components, an existing
/// ligature glyph, no `.notdef`, each sequence once.
pub(crate) fn check_ligatures(ligatures: &[Ligature], glyphs: usize) -> Result<()> {
    let mut seen = std::collections::BTreeSet::new();
    for (i, ligature) in ligatures.iter().enumerate() {
        let error = |reason: String| Err(Error::Spec(format!("ligature {i}: {reason}")));
        let n = ligature.components.len();
        if !(2..=MAX_LIGATURE_COMPONENTS).contains(&n) {
            return error(format!(
                "has {n} components, 2 to {MAX_LIGATURE_COMPONENTS} are allowed"
            ));
        }
        let all = ligature.components.iter().chain([&ligature.glyph]);
        if let Some(g) = all.clone().find(|&&g| g == 0 || usize::from(g) >= glyphs) {
            return error(format!(
                "glyph {g} is .notdef or beyond the {glyphs} glyphs"
            ));
        }
        if !seen.insert(&ligature.components) {
            return error("its components are another ligature's".into());
        }
    }
    Ok(())
}

/// The ligature substitution of `ligatures` (already checked): the sets by first component,
/// longer sequences first within a set (a shaper takes the first that matches).
fn ligature_lookup(ligatures: &[Ligature]) -> SubstitutionLookup {
    let mut by_first: std::collections::BTreeMap<u16, Vec<&Ligature>> = Default::default();
    for ligature in ligatures {
        by_first
            .entry(ligature.components[0])
            .or_default()
            .push(ligature);
    }
    let sets = by_first
        .values_mut()
        .map(|set| {
            set.sort_by_key(|l| std::cmp::Reverse(l.components.len()));
            LigatureSet::new(
                set.iter()
                    .map(|l| {
                        let rest = l.components[1..]
                            .iter()
                            .map(|&g| GlyphId16::new(g))
                            .collect();
                        TtLigature::new(GlyphId16::new(l.glyph), rest)
                    })
                    .collect(),
            )
        })
        .collect();
    SubstitutionLookup::Ligature(Lookup::new(
        LookupFlag::empty(),
        vec![LigatureSubst::format_1(
            coverage(by_first.keys().copied()),
            sets,
        )],
    ))
}

fn coverage(glyphs: impl IntoIterator<Item = u16>) -> CoverageTable {
    let mut glyphs: Vec<u16> = glyphs.into_iter().collect();
    glyphs.sort_unstable();
    glyphs.dedup();
    CoverageTable::from(glyphs.into_iter().map(GlyphId16::new).collect::<Vec<_>>())
}

/// A single substitution of `pairs` (in any order).
fn single(mut pairs: Vec<(u16, u16)>) -> SubstitutionLookup {
    pairs.sort_unstable();
    let substitutes = pairs.iter().map(|p| GlyphId16::new(p.1)).collect();
    SubstitutionLookup::Single(Lookup::new(
        LookupFlag::empty(),
        vec![SingleSubst::format_2(
            coverage(pairs.iter().map(|p| p.0)),
            substitutes,
        )],
    ))
}

/// The `GSUB` table of the cycles and the contextual rules (already checked), or `None` when
/// there is nothing to substitute.
///
/// Lookups: the contextual rules' chain (when there are rules), the cycle's chain (when the
/// cycles have two glyphs or more), the rules' single substitutions, the cycle's, and the
/// alternate substitution of `salt`/`aalt`. `calt` runs the two chains in that order.
pub(crate) fn gsub(
    alternates: &[Vec<u16>],
    steps: &std::collections::BTreeMap<u16, u16>,
    rules: &[Contextual],
    ligatures: &[Ligature],
) -> Option<Gsub> {
    let k = alternates.first().map_or(0, Vec::len);
    let cycles = k >= 2;
    if !cycles && rules.is_empty() && ligatures.is_empty() {
        return None;
    }
    let gid = GlyphId16::new;
    // The cycles sorted by default glyph: coverage tables list glyphs in order, and the
    // substitutes of a single substitution follow its coverage.
    let mut sorted: Vec<&Vec<u16>> = alternates.iter().collect();
    sorted.sort_by_key(|c| c[0]);
    let defaults = || coverage(sorted.iter().map(|c| c[0]));
    // The ligatures' lookup comes first, so that `calt` sees the ligature glyphs.
    let liga = usize::from(!ligatures.is_empty());
    let chains = usize::from(!rules.is_empty()) + usize::from(cycles);
    let rule_singles = liga + chains;
    let cycle_singles = rule_singles + rules.len();
    let mut lookups = Vec::new();
    if !ligatures.is_empty() {
        lookups.push(ligature_lookup(ligatures));
    }
    // After a glyph of `after` and before one of `before`, the rule's substitution.
    if !rules.is_empty() {
        let subtables = rules
            .iter()
            .enumerate()
            .map(|(i, rule)| {
                let record = SequenceLookupRecord::new(0, (rule_singles + i) as u16);
                SubstitutionChainContext::from(ChainedSequenceContext::format_3(
                    rule.after
                        .iter()
                        .map(|g| coverage(g.iter().copied()))
                        .collect(),
                    vec![coverage(rule.substitutions.iter().map(|s| s.0))],
                    rule.before
                        .iter()
                        .map(|g| coverage(g.iter().copied()))
                        .collect(),
                    vec![record],
                ))
            })
            .collect();
        lookups.push(SubstitutionLookup::ChainContextual(Lookup::new(
            LookupFlag::empty(),
            subtables,
        )));
    }
    // After a glyph of index i, a default glyph takes index i + its cycle's step (1 unless
    // `steps` says otherwise).
    if cycles {
        let step = |c: &Vec<u16>| steps.get(&c[0]).map_or(1, |&s| usize::from(s));
        let mut distinct: Vec<usize> = sorted.iter().map(|c| step(c)).collect();
        distinct.sort_unstable();
        distinct.dedup();
        let mut chain = Vec::new();
        for &s in &distinct {
            let stepping = || coverage(sorted.iter().filter(|c| step(c) == s).map(|c| c[0]));
            for i in 0..k {
                let j = (i + s) % k;
                if j == 0 {
                    continue;
                }
                let record = SequenceLookupRecord::new(0, (cycle_singles + j - 1) as u16);
                chain.push(SubstitutionChainContext::from(
                    ChainedSequenceContext::format_3(
                        vec![coverage(sorted.iter().map(|c| c[i]))],
                        vec![stepping()],
                        vec![],
                        vec![record],
                    ),
                ));
            }
        }
        lookups.push(SubstitutionLookup::ChainContextual(Lookup::new(
            LookupFlag::empty(),
            chain,
        )));
    }
    lookups.extend(rules.iter().map(|r| single(r.substitutions.clone())));
    if cycles {
        // Default → alternate j, j = 1..k.
        lookups.extend((1..k).map(|j| single(sorted.iter().map(|c| (c[0], c[j])).collect())));
    }
    let mut features = Vec::new();
    if chains > 0 {
        features.push((*b"calt", (liga..liga + chains).map(|l| l as u16).collect()));
    }
    if liga > 0 {
        features.push((*b"liga", vec![0u16]));
    }
    if cycles {
        // Every alternate of a default glyph, for salt and aalt.
        let sets = sorted
            .iter()
            .map(|c| AlternateSet::new(c[1..].iter().map(|&g| gid(g)).collect()))
            .collect();
        let choice = lookups.len() as u16;
        lookups.push(SubstitutionLookup::Alternate(Lookup::new(
            LookupFlag::empty(),
            vec![AlternateSubst::format_1(defaults(), sets)],
        )));
        features.push((*b"aalt", vec![choice]));
        features.push((*b"salt", vec![choice]));
    }
    // Features in tag order, as the feature list requires.
    features.sort();
    let feature_list = FeatureList::new(
        features
            .iter()
            .map(|(tag, lookups)| {
                FeatureRecord::new(Tag::new(tag), Feature::new(None, lookups.clone()))
            })
            .collect(),
    );
    let all: Vec<u16> = (0..features.len() as u16).collect();
    let script = || Script::new(Some(LangSys::new(all.clone())), vec![]);
    let scripts = ScriptList::new(vec![
        ScriptRecord::new(Tag::new(b"DFLT"), script()),
        ScriptRecord::new(Tag::new(b"latn"), script()),
    ]);
    Some(Gsub::new(
        scripts,
        feature_list,
        SubstitutionLookupList::new(lookups),
    ))
}

/// The longest context of the lookups, for `OS/2.usMaxContext`: the substituted glyph and
/// its context (one glyph before, one after).
pub(crate) fn max_context(spec: &crate::FontSpec) -> u16 {
    let cycles = spec.alternates.first().map_or(0, Vec::len) >= 2;
    let rules = spec
        .contextual
        .iter()
        .map(|r| 1 + u16::from(r.after.is_some()) + u16::from(r.before.is_some()));
    let ligatures = spec.ligatures.iter().map(|l| l.components.len() as u16);
    rules
        .chain(ligatures)
        .chain(cycles.then_some(2))
        .max()
        .unwrap_or(0)
}

/// Checks the kerning pairs: existing glyphs, each glyph in one left and one right class.
pub(crate) fn check_kerning(kerning: &[Kern], glyphs: usize) -> Result<()> {
    let mut left: Vec<Option<&[u16]>> = vec![None; glyphs];
    let mut right: Vec<Option<&[u16]>> = vec![None; glyphs];
    for kern in kerning {
        for (class, side, what) in [
            (&kern.left, &mut left, "left"),
            (&kern.right, &mut right, "right"),
        ] {
            if class.is_empty() {
                return Err(Error::Spec(format!("a kerning pair has no {what} glyph")));
            }
            for &glyph in class {
                let slot = side.get_mut(usize::from(glyph)).ok_or_else(|| {
                    Error::Spec(format!(
                        "kerned glyph {glyph} is beyond the {glyphs} glyphs"
                    ))
                })?;
                match slot {
                    Some(other) if *other != class.as_slice() => {
                        return Err(Error::Spec(format!(
                            "glyph {glyph} is in two {what} kerning classes"
                        )));
                    }
                    _ => *slot = Some(class),
                }
            }
        }
    }
    Ok(())
}

/// The `GPOS` table of the kerning (already checked): one pair-adjustment lookup under `kern`,
/// by classes; `None` without kerning.
pub(crate) fn gpos(kerning: &[Kern]) -> Option<Gpos> {
    if kerning.is_empty() {
        return None;
    }
    let mut pairs = PairPosBuilder::default();
    for kern in kerning {
        let class = |glyphs: &[u16]| glyphs.iter().map(|&g| GlyphId16::new(g)).collect();
        pairs.insert_classes(
            class(&kern.left),
            ValueRecordBuilder::new().with_x_advance(kern.adjust),
            class(&kern.right),
            ValueRecordBuilder::new(),
        );
    }
    let subtables = pairs.build(&mut VariationStoreBuilder::new(0));
    let lookup = PositionLookup::Pair(Lookup::new(LookupFlag::empty(), subtables));
    let feature = FeatureRecord::new(Tag::new(b"kern"), Feature::new(None, vec![0]));
    let script = || Script::new(Some(LangSys::new(vec![0])), vec![]);
    Some(Gpos::new(
        ScriptList::new(vec![
            ScriptRecord::new(Tag::new(b"DFLT"), script()),
            ScriptRecord::new(Tag::new(b"latn"), script()),
        ]),
        FeatureList::new(vec![feature]),
        PositionLookupList::new(vec![lookup]),
    ))
}
