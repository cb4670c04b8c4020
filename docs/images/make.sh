#!/usr/bin/env bash
# Regenerates the handwriting pictures of README.md and docs/ with the release binary:
#   docs/images/make.sh
# Every picture is a plain `ductus` run (write, plan --preview, figure) on the embedded glyph sets
# or the test fonts, seeded: the same files come out every time.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release --quiet -p ductus-cli
ductus=target/release/ductus
out=docs/images

three=$'Sphinx of black quartz, judge my vow.\nSphinx of black quartz, judge my vow.\nSphinx of black quartz, judge my vow.'

# The README's main command.
$ductus write "hello world" -o $out/hello.svg
# The same sentence three times on one page: every word draws from its own random stream.
for set in scripts readability; do
    $ductus write "$three" --glyphs $set -o $out/$set-default.svg
    $ductus write "$three" --glyphs $set --neatness 0.2 -o $out/$set-messy.svg
done
# Eight variants of one line on top of each other (one Inkscape layer each): the spread of the
# handwriting's distribution at the default neatness.
$ductus write "handwriting by optimal control" -k 8 --stroke-width 0.15 -o $out/scripts-variants.svg
# A paragraph wrapped at 120 mm, centred.
$ductus write "Letters are joined into words by the optimal control itself: the motor plans of consecutive letters are concatenated, and the pen's movement through them makes the ligatures." \
    --width 120 --align center -o $out/paragraph.svg
# Filled fonts, traced to their centerlines and fitted on the fly.
$ductus write "Sphinx of black quartz, judge my vow." -g tests/fonts/outline/Allura-Regular.ttf -o $out/allura-write.svg
$ductus write "Sphinx of black quartz, judge my vow." -g tests/fonts/outline/DejaVuSans.ttf -o $out/dejavu-write.svg

# Fitted plans (README, "From a font to motor plans"): source, Gaussians and the regenerated
# movement per glyph; and joined words of the embedded cursive (ARCHITECTURE.md, word_sheet).
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
$ductus plan tests/fonts/svg-fonts/EMSAllure.svg --chars "ductsAg" -o "$tmp/allure.json" \
    --preview $out/allure-preview.svg
$ductus plan tests/fonts/hershey/scripts.jhf --chars "handwritg" \
    --licence-file tests/fonts/hershey/COPYRIGHT -o "$tmp/scripts.json" --preview $out/scripts-preview.svg
cargo run --release --quiet -p ductus-plan --example word_sheet -- glyphs/hershey-scripts.json \
    minimum handwriting ductus > $out/words-preview.svg

# The gallery (docs/gallery.md): one sentence in every look the renderers have, the guides, a
# figure like the paper's, an animation and a contact sheet.
line="The quick brown fox jumps over the lazy dog."
$ductus write "$line" -o $out/gallery-plotter.svg
$ductus write "$line" --format brush -o $out/gallery-brush.svg
$ductus write "$line" --format brush -g readability -o $out/gallery-brush-print.svg
$ductus write "$line" --format nib -o $out/gallery-nib.svg
$ductus write "$line" --format nib -g readability -o $out/gallery-nib-print.svg
$ductus write "minimum" --size 12 --guides --stroke-width 0.5 -o $out/gallery-guides.svg
$ductus write "hello world" --format animated -o $out/gallery-animated.svg
$ductus write "handwriting" -k 6 --dpi 100 -o $out/gallery-sheet.png
$ductus figure readability --text N -k 10 -o $out/figure-n.svg
$ductus figure --text hello -k 8 --seed 2 -o $out/figure-hello.svg

# Fonts (docs/fonts.md): the embedded sets as WOFF2, used by a web page in headless Chromium
# (the page is made here, in the temporary folder), next to `ductus write` of the same text.
font_text="hello hello, banana cabana"
$ductus font -o "$tmp/scripts.woff2"
$ductus font -g readability -o "$tmp/print.woff2"
$ductus font --pen nib -k 8 -o "$tmp/nib.woff2"
cat > "$tmp/fonts.html" <<HTML
<!doctype html><html><head><style>
@font-face { font-family: Scripts; src: url(scripts.woff2) format("woff2"); }
@font-face { font-family: Print; src: url(print.woff2) format("woff2"); }
@font-face { font-family: Nib; src: url(nib.woff2) format("woff2"); }
body { margin: 16px 24px; background: #fff; color: #111; }
p { margin: 0 0 6px; line-height: 1.25; }
small { font: 13px sans-serif; color: #777; display: block; margin-top: 10px; }
</style></head><body>
<small>Ductus Hershey Script Simplex (brush, 5 forms)</small><p style="font: 60px Scripts">$font_text</p>
<small>Ductus EMS Readability (brush, 5 forms)</small><p style="font: 52px Print">$font_text</p>
<small>Ductus Hershey Script Simplex (nib, 8 forms)</small><p style="font: 60px Nib">aaaaaaaa mmmm</p>
</body></html>
HTML
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=900,310 \
    --virtual-time-budget=3000 --screenshot="$out/font-web.png" "file://$tmp/fonts.html" 2>/dev/null
$ductus write "$font_text" --format brush -o $out/font-write.svg
# Joined cursive (docs/fonts.md, "Joined cursive"): words in the TTF, each one piece of ink.
$ductus font -o "$tmp/joined.ttf"
cat > "$tmp/joined.html" <<HTML
<!doctype html><html><head><style>
@font-face { font-family: Joined; src: url(joined.ttf); }
body { margin: 8px 24px; background: #fff; color: #111; }
p { margin: 0; font: 72px Joined; line-height: 1.3; }
</style></head><body><p>minimum summer banana</p><p>cursive writing, joined</p></body></html>
HTML
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=900,220 \
    --virtual-time-budget=3000 --screenshot="$out/font-joined.png" "file://$tmp/joined.html" 2>/dev/null
# The editor (docs/editor.md, README): `ductus edit` on the embedded cursive, its "a" open, shot
# by headless Chromium from the running server.
$ductus edit scripts --port 0 > "$tmp/edit.url" &
editor=$!
for _ in $(seq 50); do grep -q http "$tmp/edit.url" 2>/dev/null && break; sleep 0.1; done
url=$(grep -o 'http://[^ ]*' "$tmp/edit.url")
chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1200,760 \
    --user-data-dir="$tmp/chromium" --virtual-time-budget=4000 \
    --screenshot="$out/editor.png" "${url}#a" 2>/dev/null
kill -INT $editor
wait $editor
