// The SVG that PLplot's svg device writes, rewritten as the same picture in a fraction of
// the bytes, so that a report can inline a hundred figures and stay small:
//  - each run of consecutive unfilled <polyline>s with identical attributes becomes one
//    <path>, its points rounded to 0.1 user unit (1/7200 of a 720-unit-wide figure, far
//    below a screen pixel) and written as relative moves, exactly (in integer tenths, so
//    the rounding does not accumulate); a polyline that starts where the previous one
//    ended continues its subpath. A filled polyline becomes a path of its own (joined,
//    fills would depend on their neighbours' winding);
//  - attributes that repeat their defaults are dropped (stroke-opacity and fill-opacity 1,
//    font-style and font-weight normal, text x 0, dominant-baseline no-change), the text's
//    font family is set once on the root, numbers are written with at most two decimals
//    and no trailing zeros, and #RRGGBB as #RGB where that is exact;
//  - clip paths that cover the whole viewBox (PLplot clips each text to the page) are
//    removed with the groups that do nothing but apply them;
//  - character references to printable ASCII are written as the characters themselves,
//    except < > & which stay escaped.
// Reads the subset of XML PLplot writes (elements, quoted attributes, text, comments, an
// XML declaration); throws IoError naming what it could not read.
#pragma once

#include <string>

namespace cablefit {

std::string CompactSvg(const std::string& svg);

}  // namespace cablefit
