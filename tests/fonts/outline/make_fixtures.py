#!/usr/bin/env python3
"""Generates the synthetic test fonts of this folder with fontTools' fontBuilder.

    pip install fonttools      # tested with fontTools 4.61
    python3 tests/fonts/outline/make_fixtures.py

Writes, next to this script:
- SingleLine-Double.ttf: glyf font whose letters are pen paths traced out and back
  ("double-line" contours enclosing no area);
- SingleLine-Open.ttf: glyf font whose contours are open pen paths (the implicit closing
  segment is not part of the drawing);
- SingleLine.ttc: a TrueType collection of the two fonts above (face 0 Double, 1 Open);
- Stems-VF.otf: CFF2 variable font (axis wght 100..800) built with varLib from two masters
  whose 'l' stem is 40 units wide at wght 100 and 200 units at wght 800.
All are dedicated to the public domain (CC0), like this script.
"""
import os

from fontTools.designspaceLib import AxisDescriptor, DesignSpaceDocument, SourceDescriptor
from fontTools.fontBuilder import FontBuilder
from fontTools.pens.t2CharStringPen import T2CharStringPen
from fontTools.pens.ttGlyphPen import TTGlyphPen
from fontTools.ttLib import TTCollection, TTFont
from fontTools import varLib

HERE = os.path.dirname(os.path.abspath(__file__))
UPM = 1000


def polyline(pen, points, back):
    """One contour through `points`; with `back`, returns along the same points (double line)."""
    pts = list(points) + (list(reversed(points[1:-1])) if back else [])
    pen.moveTo(pts[0])
    for p in pts[1:]:
        pen.lineTo(p)
    pen.closePath()


def curve_o(pen, back):
    """An 'o' drawn as a closed loop of quadratic curves (a loop is closed in both fonts)."""
    del back
    pen.moveTo((250, 0))
    pen.qCurveTo((450, 0), (450, 250))
    pen.qCurveTo((450, 500), (250, 500))
    pen.qCurveTo((50, 500), (50, 250))
    pen.qCurveTo((50, 0), (250, 0))
    pen.closePath()


def curve_c(pen, back):
    """A 'c': an open arc; out and back in the double-line font."""
    pen.moveTo((420, 420))
    pen.qCurveTo((250, 560), (80, 420))
    pen.qCurveTo((0, 250), (80, 80))
    pen.qCurveTo((250, -60), (420, 80))
    if back:
        pen.qCurveTo((250, -60), (80, 80))
        pen.qCurveTo((0, 250), (80, 420))
        pen.qCurveTo((250, 560), (420, 420))
    pen.closePath()


GLYPHS = {
    # name: (codepoint, advance, draw(pen, back))
    "l": (ord("l"), 300, lambda pen, back: polyline(pen, [(150, 0), (150, 700)], back)),
    "v": (ord("v"), 500, lambda pen, back: polyline(pen, [(50, 500), (250, 0), (450, 500)], back)),
    "i": (ord("i"), 300, lambda pen, back: (polyline(pen, [(150, 0), (150, 450)], back),
                                           polyline(pen, [(150, 600), (150, 640)], back))),
    "x": (ord("x"), 500, lambda pen, back: (polyline(pen, [(50, 0), (450, 500)], back),
                                           polyline(pen, [(50, 500), (450, 0)], back))),
    "t": (ord("t"), 400, lambda pen, back: (polyline(pen, [(200, 700), (200, 0)], back),
                                           polyline(pen, [(50, 450), (350, 450)], back))),
    "hyphen": (ord("-"), 400, lambda pen, back: polyline(pen, [(50, 300), (350, 300)], back)),
    "L": (ord("L"), 500, lambda pen, back: polyline(pen, [(80, 700), (80, 0), (450, 0)], back)),
    "o": (ord("o"), 500, curve_o),
    "c": (ord("c"), 500, curve_c),
}


def empty_glyph():
    return TTGlyphPen(None).glyph()


def build_glyf(path, family, back):
    order = [".notdef", "space"] + list(GLYPHS)
    fb = FontBuilder(UPM, isTTF=True)
    fb.setupGlyphOrder(order)
    cmap = {ord(" "): "space"}
    glyphs = {".notdef": empty_glyph(), "space": empty_glyph()}
    metrics = {".notdef": (500, 0), "space": (250, 0)}
    for name, (cp, advance, draw) in GLYPHS.items():
        pen = TTGlyphPen(None)
        draw(pen, back)
        glyphs[name] = pen.glyph()
        cmap[cp] = name
        metrics[name] = (advance, 0)
    fb.setupCharacterMap(cmap)
    fb.setupGlyf(glyphs)
    for name, (advance, _) in metrics.items():
        metrics[name] = (advance, getattr(glyphs[name], "xMin", 0))
    fb.setupHorizontalMetrics(metrics)
    fb.setupHorizontalHeader(ascent=800, descent=-200)
    fb.setupNameTable({"familyName": family, "styleName": "Regular",
                       "copyright": "Generated test font, public domain (CC0)"})
    fb.setupOS2(sTypoAscender=800, sTypoDescender=-200, usWinAscent=800, usWinDescent=200,
                sxHeight=500, sCapHeight=700)
    fb.setupPost()
    fb.save(path)


def stem_l(pen, width):
    """'l' as a rectangle stem of the given width, centred at x = 150."""
    x0, x1 = 150 - width / 2, 150 + width / 2
    pen.moveTo((x0, 0))
    pen.lineTo((x1, 0))
    pen.lineTo((x1, 700))
    pen.lineTo((x0, 700))
    pen.closePath()


def stem_o(pen, width):
    """'o' as two loops of four cubics each, the counter inset by the stem width (the counter
    stays open at wght 800: 20 units wide)."""
    k = 0.5523  # control-point distance of a quarter ellipse, as a fraction of the radius

    def loop(rx, ry, clockwise):
        cx, cy = 250, 250
        # Quarter arcs from east to north to west to south (counter-clockwise).
        quarters = [((1, 0), (0, 1)), ((0, 1), (-1, 0)), ((-1, 0), (0, -1)), ((0, -1), (1, 0))]
        if clockwise:
            quarters = [(b, a) for a, b in reversed(quarters)]
        point = lambda d: (cx + d[0] * rx, cy + d[1] * ry)
        pen.moveTo(point(quarters[0][0]))
        for a, b in quarters:
            c1 = (cx + (a[0] + b[0] * k) * rx, cy + (a[1] + b[1] * k) * ry)
            c2 = (cx + (b[0] + a[0] * k) * rx, cy + (b[1] + a[1] * k) * ry)
            pen.curveTo(c1, c2, point(b))
        pen.closePath()

    loop(220, 250, False)
    loop(220 - width, 250 - width, True)


def build_cff_master(path, width):
    order = [".notdef", "space", "l", "o"]
    fb = FontBuilder(UPM, isTTF=False)
    fb.setupGlyphOrder(order)
    fb.setupCharacterMap({ord(" "): "space", ord("l"): "l", ord("o"): "o"})
    charstrings = {}
    for name, draw in ((".notdef", None), ("space", None), ("l", stem_l), ("o", stem_o)):
        pen = T2CharStringPen(300, None)
        if draw:
            draw(pen, width)
        charstrings[name] = pen.getCharString()
    fb.setupCFF("StemsVF", {"FullName": "Stems VF"}, charstrings, {})
    fb.setupHorizontalMetrics({".notdef": (500, 0), "space": (250, 0), "l": (300, 0), "o": (500, 0)})
    fb.setupHorizontalHeader(ascent=800, descent=-200)
    fb.setupNameTable({"familyName": "Stems VF", "styleName": "Regular",
                       "copyright": "Generated test font, public domain (CC0)"})
    fb.setupOS2(sTypoAscender=800, sTypoDescender=-200, usWinAscent=800, usWinDescent=200)
    fb.setupPost()
    fb.save(path)


def build_variable(path):
    tmp = [os.path.join(HERE, f"_master{i}.otf") for i in (0, 1)]
    build_cff_master(tmp[0], 40)
    build_cff_master(tmp[1], 200)
    doc = DesignSpaceDocument()
    axis = AxisDescriptor()
    axis.tag, axis.name, axis.minimum, axis.default, axis.maximum = "wght", "Weight", 100, 100, 800
    doc.addAxis(axis)
    for file, wght in zip(tmp, (100, 800)):
        src = SourceDescriptor()
        src.path = file
        src.location = {"Weight": wght}
        doc.addSource(src)
    font, _, _ = varLib.build(doc)
    font.save(path)
    for file in tmp:
        os.remove(file)


def main():
    build_glyf(os.path.join(HERE, "SingleLine-Double.ttf"), "SingleLine Double", back=True)
    build_glyf(os.path.join(HERE, "SingleLine-Open.ttf"), "SingleLine Open", back=False)
    collection = TTCollection()
    collection.fonts = [TTFont(os.path.join(HERE, f"SingleLine-{n}.ttf")) for n in ("Double", "Open")]
    collection.save(os.path.join(HERE, "SingleLine.ttc"))
    build_variable(os.path.join(HERE, "Stems-VF.otf"))
    for name in ("SingleLine-Double.ttf", "SingleLine-Open.ttf", "Stems-VF.otf"):
        font = TTFont(os.path.join(HERE, name))
        print(name, sorted(font.keys()))


if __name__ == "__main__":
    main()
