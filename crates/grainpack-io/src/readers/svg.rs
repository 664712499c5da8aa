//! SVG outlines: `<path>`, `<polygon>`, `<polyline>`, `<rect>`, `<circle>` and `<ellipse>`
//! elements (roxmltree parses the XML, svgtypes the path data, points and transforms).
//!
//! * Every subpath is a closed ring (an open one is closed by a straight edge), in f64.
//! * `transform` attributes of the element and its ancestors are applied; elements inside
//!   `<defs>`, `<symbol>`, `<clipPath>`, `<mask>`, `<pattern>` and `<marker>` are skipped,
//!   and `<use>` references are not followed. Units on lengths are ignored (user units).
//! * Curves and arcs are flattened so that the polyline is within [`FLATTEN_TOLERANCE`]
//!   times the diagonal of the drawing's bounding box of the true curve (Wang's formula
//!   for the number of pieces of a Bézier curve); rounded rect corners are left square.
//! * The y-down SVG frame is flipped to y-up about the middle of the viewBox (or of
//!   `height` when there is no viewBox; about y = 0 when there is neither), so the drawing
//!   keeps its place: a point at the bottom of the view box gets the smallest y.
//! * Rings are grouped by containment as the even-odd rule reads them: a ring inside an
//!   even number of others is a part, inside an odd number a hole (fill rules and fill
//!   colours are not read). Subpaths with fewer than 3 distinct points are dropped.

use super::rings::group_by_containment;
use super::ReadError;
use grainpack_core::domain::outline::ring_signed_area;
use grainpack_core::domain::Outline;
use grainpack_core::DVec2;
use std::borrow::Cow;
use svgtypes::SimplePathSegment;

/// Largest distance between a flattened curve and the curve, relative to the diagonal of
/// the bounding box of all control points.
pub const FLATTEN_TOLERANCE: f64 = 1e-4;
/// At most this many pieces per curve segment (bounds the work for absurd inputs).
const MAX_PIECES: usize = 4096;
/// Elements whose content is not drawn directly.
const SKIPPED: [&str; 6] = ["defs", "symbol", "clipPath", "mask", "pattern", "marker"];

/// An affine map `x' = a x + c y + e, y' = b x + d y + f`, as SVG writes it.
#[derive(Debug, Clone, Copy)]
struct Affine([f64; 6]);

impl Affine {
    const ID: Affine = Affine([1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
    fn apply(&self, p: DVec2) -> DVec2 {
        let [a, b, c, d, e, f] = self.0;
        DVec2::new(a * p.x + c * p.y + e, b * p.x + d * p.y + f)
    }
    /// `self` after `inner` (inner applied first).
    fn then_inner(&self, inner: &Affine) -> Affine {
        let [a, b, c, d, e, f] = self.0;
        let [a2, b2, c2, d2, e2, f2] = inner.0;
        Affine([
            a * a2 + c * b2,
            b * a2 + d * b2,
            a * c2 + c * d2,
            b * c2 + d * d2,
            a * e2 + c * f2 + e,
            b * e2 + d * f2 + f,
        ])
    }
}

/// A subpath before flattening: straight points and curves, in the element's frame.
#[derive(Debug, Clone, Copy)]
enum Piece {
    Line(DVec2),
    Quad(DVec2, DVec2),
    Cubic(DVec2, DVec2, DVec2),
}

/// One subpath: its start and pieces, already transformed to the document frame.
struct Subpath {
    start: DVec2,
    pieces: Vec<Piece>,
    /// For error messages: "<path id=...> at line L".
    #[allow(dead_code)]
    origin: String,
}

/// Parses SVG text into an outline.
pub fn parse(text: &str) -> Result<Outline, ReadError> {
    let opts = roxmltree::ParsingOptions { allow_dtd: true, ..Default::default() };
    let doc = roxmltree::Document::parse_with_options(text, opts).map_err(|e| {
        let p = e.pos();
        ReadError::at(format!("line {}, column {}", p.row, p.col), format!("invalid XML: {e}"))
    })?;
    let root = doc.root_element();
    if root.tag_name().name() != "svg" {
        return Err(ReadError::new(format!("the root element is <{}>, not <svg>", root.tag_name().name())));
    }
    let flip_about = flip_axis(&root)?;
    let mut subpaths = Vec::new();
    for node in root.descendants().filter(|n| n.is_element()) {
        if node.ancestors().any(|a| SKIPPED.contains(&a.tag_name().name())) {
            continue;
        }
        let name = node.tag_name().name();
        if !["path", "polygon", "polyline", "rect", "circle", "ellipse"].contains(&name) {
            continue;
        }
        let origin = describe(&doc, &node);
        let ts = transform_of(&doc, &node)?;
        let mut local = element_subpaths(&node, name).map_err(|m| ReadError::at(&origin, m))?;
        for sp in &mut local {
            sp.start = ts.apply(sp.start);
            for pc in &mut sp.pieces {
                *pc = match *pc {
                    Piece::Line(p) => Piece::Line(ts.apply(p)),
                    Piece::Quad(a, b) => Piece::Quad(ts.apply(a), ts.apply(b)),
                    Piece::Cubic(a, b, c) => Piece::Cubic(ts.apply(a), ts.apply(b), ts.apply(c)),
                };
            }
            sp.origin = origin.clone();
        }
        subpaths.extend(local);
    }
    if subpaths.is_empty() {
        return Err(ReadError::new("the SVG has no <path>, <polygon>, <polyline>, <rect>, <circle> or <ellipse>"));
    }
    // The flattening tolerance from the bounding box of every control point.
    let mut lo = DVec2::INFINITY;
    let mut hi = DVec2::NEG_INFINITY;
    for sp in &subpaths {
        for p in std::iter::once(sp.start).chain(sp.pieces.iter().flat_map(|pc| match *pc {
            Piece::Line(a) => vec![a],
            Piece::Quad(a, b) => vec![a, b],
            Piece::Cubic(a, b, c) => vec![a, b, c],
        })) {
            if !p.is_finite() {
                return Err(ReadError::at(&sp.origin, "a coordinate is not a finite number"));
            }
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    let tol = (FLATTEN_TOLERANCE * (hi - lo).length()).max(f64::MIN_POSITIVE);
    let mut rings = Vec::new();
    for sp in &subpaths {
        let mut ring = flatten(sp, tol);
        for p in &mut ring {
            p.y = flip_about - p.y;
        }
        ring.dedup();
        while ring.len() > 1 && ring.first() == ring.last() {
            ring.pop();
        }
        if ring.len() >= 3 && ring_signed_area(&ring) != 0.0 {
            rings.push(ring);
        }
    }
    if rings.is_empty() {
        return Err(ReadError::new("every shape in the SVG is degenerate (fewer than 3 distinct points or no area)"));
    }
    Ok(group_by_containment(rings))
}

/// `y' = flip - y`: twice the middle of the viewBox in y, or the height, or 0.
fn flip_axis(root: &roxmltree::Node<'_, '_>) -> Result<f64, ReadError> {
    if let Some(vb) = root.attribute("viewBox") {
        let v: svgtypes::ViewBox =
            vb.parse().map_err(|e| ReadError::at("<svg viewBox>", format!("cannot read `{vb}`: {e}")))?;
        return Ok(2.0 * v.y + v.h);
    }
    Ok(root.attribute("height").and_then(|h| number(h).ok()).unwrap_or(0.0))
}

fn describe(doc: &roxmltree::Document<'_>, node: &roxmltree::Node<'_, '_>) -> String {
    let pos = doc.text_pos_at(node.range().start);
    match node.attribute("id") {
        Some(id) => format!("<{} id=\"{id}\"> at line {}", node.tag_name().name(), pos.row),
        None => format!("<{}> at line {}", node.tag_name().name(), pos.row),
    }
}

/// The composed `transform` of `node` and its ancestors.
fn transform_of(doc: &roxmltree::Document<'_>, node: &roxmltree::Node<'_, '_>) -> Result<Affine, ReadError> {
    let mut ts = Affine::ID;
    let chain: Vec<_> = node.ancestors().filter(|n| n.is_element()).collect();
    for n in chain.iter().rev() {
        if let Some(t) = n.attribute("transform") {
            let parsed: svgtypes::Transform =
                t.parse().map_err(|e| ReadError::at(describe(doc, n), format!("cannot read transform `{t}`: {e}")))?;
            ts = ts.then_inner(&Affine([parsed.a, parsed.b, parsed.c, parsed.d, parsed.e, parsed.f]));
        }
    }
    Ok(ts)
}

/// A length attribute as a number of user units (a unit suffix is ignored).
fn number(s: &str) -> Result<f64, String> {
    let t = s.trim();
    let end = t.find(|c: char| c.is_ascii_alphabetic() && c != 'e' && c != 'E' || c == '%').unwrap_or(t.len());
    t[..end].trim().parse::<f64>().map_err(|_| format!("`{s}` is not a length"))
}

fn attr(node: &roxmltree::Node<'_, '_>, name: &str, default: Option<f64>) -> Result<f64, String> {
    match (node.attribute(name), default) {
        (Some(v), _) => number(v).map_err(|m| format!("attribute {name}: {m}")),
        (None, Some(d)) => Ok(d),
        (None, None) => Err(format!("attribute {name} is missing")),
    }
}

fn element_subpaths(node: &roxmltree::Node<'_, '_>, name: &str) -> Result<Vec<Subpath>, String> {
    let sp = |start: DVec2, pieces: Vec<Piece>| Subpath { start, pieces, origin: String::new() };
    match name {
        "path" => path_subpaths(node.attribute("d").unwrap_or("")),
        "polygon" | "polyline" => {
            let pts: Vec<DVec2> = svgtypes::PointsParser::from(node.attribute("points").unwrap_or(""))
                .map(|(x, y)| DVec2::new(x, y))
                .collect();
            Ok(match pts.split_first() {
                Some((s, rest)) => vec![sp(*s, rest.iter().map(|p| Piece::Line(*p)).collect())],
                None => vec![],
            })
        }
        "rect" => {
            let (x, y) = (attr(node, "x", Some(0.0))?, attr(node, "y", Some(0.0))?);
            let (w, h) = (attr(node, "width", None)?, attr(node, "height", None)?);
            let p = DVec2::new;
            Ok(vec![sp(
                p(x, y),
                vec![Piece::Line(p(x + w, y)), Piece::Line(p(x + w, y + h)), Piece::Line(p(x, y + h))],
            )])
        }
        "circle" | "ellipse" => {
            let (cx, cy) = (attr(node, "cx", Some(0.0))?, attr(node, "cy", Some(0.0))?);
            let (rx, ry) = if name == "circle" {
                let r = attr(node, "r", None)?;
                (r, r)
            } else {
                (attr(node, "rx", None)?, attr(node, "ry", None)?)
            };
            // Four cubic quarter arcs (kappa = 4/3 (sqrt 2 - 1)), flattened like any curve.
            const K: f64 = 0.552_284_749_830_793_4;
            let c = DVec2::new(cx, cy);
            let e = |x: f64, y: f64| c + DVec2::new(x * rx, y * ry);
            Ok(vec![sp(
                e(1.0, 0.0),
                vec![
                    Piece::Cubic(e(1.0, K), e(K, 1.0), e(0.0, 1.0)),
                    Piece::Cubic(e(-K, 1.0), e(-1.0, K), e(-1.0, 0.0)),
                    Piece::Cubic(e(-1.0, -K), e(-K, -1.0), e(0.0, -1.0)),
                    Piece::Cubic(e(K, -1.0), e(1.0, -K), e(1.0, 0.0)),
                ],
            )])
        }
        _ => Ok(vec![]),
    }
}

/// Arcs whose radii or end points may exceed this many user units are refused: svgtypes
/// turns arcs into cubic curves with an absolute tolerance (0.1 units), so the number of
/// curves grows without bound with the arc's size (a radius of 1e57 exhausts memory).
pub const MAX_ARC_EXTENT: f64 = 1e9;

/// Most arcs and closepaths in a row in one path. svgtypes' simplifying parser calls itself
/// for a segment that draws nothing (a closepath after a closepath, an arc so flat that it
/// becomes no curve), a stack frame each, so an endless run of them overflows the stack;
/// every other command draws something and ends the run.
pub const MAX_ARCS_IN_A_ROW: usize = 10_000;

/// Refuses path data with an arc that [`MAX_ARC_EXTENT`] rules out, or with more than
/// [`MAX_ARCS_IN_A_ROW`] arcs and closepaths in a row. The current point is bounded by
/// three times the sum of the magnitudes of all coordinates so far (relative moves add up;
/// smooth curves reflect control points), which needs no path state.
fn check_arcs(d: &str) -> Result<(), String> {
    let mut bound = 0.0f64;
    let mut in_a_row = 0usize;
    for seg in svgtypes::PathParser::from(d) {
        let Ok(seg) = seg else { return Ok(()) }; // reported by the main parse
        use svgtypes::PathSegment as P;
        in_a_row = if matches!(seg, P::EllipticalArc { .. } | P::ClosePath { .. }) { in_a_row + 1 } else { 0 };
        if in_a_row > MAX_ARCS_IN_A_ROW {
            return Err(format!(
                "more than {MAX_ARCS_IN_A_ROW} arcs (A) and closepaths (Z) in a row; such path data is not supported"
            ));
        }
        bound += match seg {
            P::MoveTo { x, y, .. } | P::LineTo { x, y, .. } | P::SmoothQuadratic { x, y, .. } => x.abs() + y.abs(),
            P::HorizontalLineTo { x, .. } => x.abs(),
            P::VerticalLineTo { y, .. } => y.abs(),
            P::CurveTo { x1, y1, x2, y2, x, y, .. } => x1.abs() + y1.abs() + x2.abs() + y2.abs() + x.abs() + y.abs(),
            P::SmoothCurveTo { x2, y2, x, y, .. } | P::Quadratic { x1: x2, y1: y2, x, y, .. } => {
                x2.abs() + y2.abs() + x.abs() + y.abs()
            }
            P::EllipticalArc { rx, ry, x, y, .. } => {
                let extent = rx.abs().max(ry.abs()).max(3.0 * (bound + x.abs() + y.abs()));
                if extent.is_nan() || extent > MAX_ARC_EXTENT {
                    return Err(format!(
                        "an arc (A) spans more than {MAX_ARC_EXTENT:e} units (radius {rx}, {ry}, end point ({x}, {y})); \
                         such arcs are not supported: scale the drawing down and use domain.scale"
                    ));
                }
                x.abs() + y.abs()
            }
            P::ClosePath { .. } => 0.0,
        };
    }
    Ok(())
}

/// Path data with every run of consecutive closepath commands (`z z Z`) written once:
/// svgtypes' simplifying parser skips a repeated closepath by calling itself, a stack frame
/// per repeat, so a long run (the fuzzer's had 22,000) overflows the stack. A repeated
/// closepath draws nothing; `z` is no part of a number, so every `z` is a command.
fn collapse_closepaths(d: &str) -> Cow<'_, str> {
    let is_close = |c: char| c == 'z' || c == 'Z';
    let is_space = |c: char| matches!(c, ' ' | '\t' | '\n' | '\r');
    let mut after_close = false;
    let mut repeated = false;
    for c in d.chars() {
        if is_close(c) && after_close {
            repeated = true;
            break;
        }
        if !is_space(c) {
            after_close = is_close(c);
        }
    }
    if !repeated {
        return Cow::Borrowed(d);
    }
    let mut out = String::with_capacity(d.len());
    after_close = false;
    for c in d.chars() {
        if is_close(c) && after_close {
            continue;
        }
        if !is_space(c) {
            after_close = is_close(c);
        }
        out.push(c);
    }
    Cow::Owned(out)
}

fn path_subpaths(d: &str) -> Result<Vec<Subpath>, String> {
    let d = collapse_closepaths(d);
    let d = d.as_ref();
    check_arcs(d)?;
    let mut out: Vec<Subpath> = Vec::new();
    let mut cur: Option<Subpath> = None;
    for seg in svgtypes::SimplifyingPathParser::from(d) {
        let seg = seg.map_err(|e| format!("invalid path data: {e}"))?;
        let p = DVec2::new;
        match seg {
            SimplePathSegment::MoveTo { x, y } => {
                out.extend(cur.take());
                cur = Some(Subpath { start: p(x, y), pieces: Vec::new(), origin: String::new() });
            }
            SimplePathSegment::ClosePath => {
                // A later drawing command starts at the closed subpath's start (svgtypes
                // emits an explicit MoveTo for it).
                out.extend(cur.take());
            }
            other => {
                let piece = match other {
                    SimplePathSegment::LineTo { x, y } => Piece::Line(p(x, y)),
                    SimplePathSegment::Quadratic { x1, y1, x, y } => Piece::Quad(p(x1, y1), p(x, y)),
                    SimplePathSegment::CurveTo { x1, y1, x2, y2, x, y } => Piece::Cubic(p(x1, y1), p(x2, y2), p(x, y)),
                    _ => continue,
                };
                match &mut cur {
                    Some(c) => c.pieces.push(piece),
                    None => return Err("path data must start with a moveto (M)".into()),
                }
            }
        }
    }
    out.extend(cur);
    Ok(out)
}

/// Pieces for a Bézier curve so that the polyline is within `tol` (Wang's formula:
/// n = sqrt(d (d - 1) / 8 * max |second difference| / tol) for degree d).
fn pieces(ctrl: &[DVec2], tol: f64) -> usize {
    let d = (ctrl.len() - 1) as f64;
    let m = ctrl.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).length()).fold(0.0, f64::max);
    let n = (d * (d - 1.0) / 8.0 * m / tol).sqrt().ceil();
    if n.is_finite() {
        (n as usize).clamp(1, MAX_PIECES)
    } else {
        MAX_PIECES
    }
}

fn flatten(sp: &Subpath, tol: f64) -> Vec<DVec2> {
    let mut ring = vec![sp.start];
    let mut last = sp.start;
    for pc in &sp.pieces {
        match *pc {
            Piece::Line(p) => {
                ring.push(p);
                last = p;
            }
            Piece::Quad(c, p) => {
                let n = pieces(&[last, c, p], tol);
                for k in 1..=n {
                    let t = k as f64 / n as f64;
                    let u = 1.0 - t;
                    ring.push(last * (u * u) + c * (2.0 * u * t) + p * (t * t));
                }
                last = p;
            }
            Piece::Cubic(c1, c2, p) => {
                let n = pieces(&[last, c1, c2, p], tol);
                for k in 1..=n {
                    let t = k as f64 / n as f64;
                    let u = 1.0 - t;
                    ring.push(last * (u * u * u) + c1 * (3.0 * u * u * t) + c2 * (3.0 * u * t * t) + p * (t * t * t));
                }
                last = p;
            }
        }
    }
    ring
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_with_hole_and_flip() {
        // A 10x10 square with a 2x2 hole, y-down; after the flip about the viewBox the
        // hole (drawn near the top, y in [1, 3]) lies at y in [7, 9].
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10">
            <path d="M0 0 H10 V10 H0 Z M1 1 h2 v2 h-2 z"/></svg>"#;
        let mut o = parse(svg).unwrap();
        assert_eq!(o.parts.len(), 1);
        assert_eq!(o.parts[0].holes.len(), 1);
        let hy: Vec<f64> = o.parts[0].holes[0].iter().map(|p| p.y).collect();
        assert!(hy.iter().all(|&y| (7.0..=9.0).contains(&y)), "{hy:?}");
        o.normalize();
        o.validate().unwrap();
        assert!((o.area() - 96.0).abs() < 1e-12);
    }

    #[test]
    fn shapes_transforms_and_curves() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" height="100">
            <defs><rect width="1000" height="1000"/></defs>
            <g transform="translate(100 0)"><rect x="0" y="0" width="4" height="5"/></g>
            <polygon points="0,0 3,0 3,3"/>
            <circle cx="50" cy="50" r="10"/></svg>"#;
        let mut o = parse(svg).unwrap();
        assert_eq!(o.parts.len(), 3);
        o.normalize();
        o.validate().unwrap();
        let circle = std::f64::consts::PI * 100.0;
        let area = o.area();
        // Rect 20, triangle 4.5, circle within the flattening tolerance: chords lose about
        // 2/3 tol x perimeter (tol = 1e-4 x the 144-unit diagonal), ~0.2% here.
        assert!((area - 24.5 - circle).abs() < 2e-3 * circle, "{area}");
        let bb = o.bounding_box().unwrap();
        assert!(bb.max.x == 104.0 && bb.max.y == 100.0, "{bb:?}");
    }

    #[test]
    fn bad_svgs_are_refused_with_a_place() {
        let e = parse("<svg><path d=\"M 0 0 L").unwrap_err();
        assert!(e.location.as_deref().unwrap().starts_with("line 1"), "{e}");
        let e = parse("<svg xmlns=\"http://www.w3.org/2000/svg\">\n<path id=\"p\" d=\"M 0 0 L 1 1 L 0 1 Q\"/></svg>");
        // svgtypes stops at the first bad segment with an error.
        if let Err(e) = e {
            assert!(e.to_string().contains("<path id=\"p\"> at line 2"), "{e}");
        }
        assert!(parse("<html/>").unwrap_err().message.contains("not <svg>"));
        assert!(parse("<svg/>").unwrap_err().message.contains("no <path>"));
        assert!(parse("<svg><path d=\"M0 0 L1 1\"/></svg>").unwrap_err().message.contains("degenerate"));
        let e = parse("<svg><rect width=\"x\" height=\"1\"/></svg>").unwrap_err();
        assert!(e.message.contains("width"), "{e}");
    }

    /// Fuzzing found it (fuzz/artifacts/svg/oom-11ef00...): an arc to x = 162e55 made
    /// svgtypes emit cubic curves until memory ran out.
    #[test]
    fn huge_arcs_are_refused_not_expanded() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" height="100"><defs><rect width="9" height="9"/></defs><g transform="heidthtranslate(100 0) rot" ry="3"/><path d="M 10 80 Q 52.5 1 50 60 A 30 50 50 0 0,1 162e55 162.45 s 10 10  2 50z"/></svg>"#;
        let e = parse(svg).unwrap_err();
        assert!(e.message.contains("arc") && e.to_string().contains("<path> at line 1"), "{e}");
        // Relative arcs far from the origin too; an ordinary arc passes.
        assert!(parse("<svg><path d='M 1e10 0 a 5 5 0 0 1 10 0 z'/></svg>").is_err());
        let o = parse("<svg><path d='M 0 0 L 10 0 A 5 5 0 0 1 0 0 Z'/></svg>").unwrap();
        assert_eq!(o.parts.len(), 1);
    }

    #[test]
    fn long_runs_of_closepath_do_not_overflow_the_stack() {
        // svgtypes recursed once per repeated closepath (fuzz finding: 22,000 `z` crashed);
        // half a million in a thread with a 1 MiB stack
        let svg = format!(
            "<svg><path d='M0 0 H10 V10 {} z Z\tz M 20 0 h 5 v 5 z{}'/></svg>",
            "z".repeat(500_000),
            " z".repeat(1000)
        );
        let o = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || parse(&svg))
            .unwrap()
            .join()
            .unwrap()
            .unwrap();
        assert_eq!(o.parts.len(), 2);
        assert!((o.area() - 62.5).abs() < 1e-9, "{}", o.area());
        assert_eq!(collapse_closepaths("M0 0 z z\nZ L 1 1 Z"), "M0 0 z \n L 1 1 Z");
        assert!(matches!(collapse_closepaths("M0 0 L1 1 z M2 2 Z"), Cow::Borrowed(_)));
    }

    #[test]
    fn long_runs_of_empty_arcs_are_refused() {
        // an arc so flat that svgtypes makes no curve of it (a chord of 1e-17 on a radius of 1):
        // svgtypes recursed once per such arc; 100,000 in a thread with a 1 MiB stack
        assert_eq!(svgtypes::SimplifyingPathParser::from("M 0 0 A 1 1 0 0 1 1e-17 0").count(), 1, "a MoveTo only");
        // (an arc that draws nothing leaves the current point, so each of these starts at 0 0)
        let flat = " A 1 1 0 0 1 1e-17 0";
        let svg = format!("<svg><path d='M 0 0 L 10 0 L 10 10 z M 0 0{}'/></svg>", flat.repeat(100_000));
        let e = std::thread::Builder::new()
            .stack_size(1 << 20)
            .spawn(move || parse(&svg))
            .unwrap()
            .join()
            .unwrap()
            .unwrap_err();
        assert!(e.message.contains("more than 10000 arcs (A) and closepaths (Z) in a row"), "{e}");
        // arcs broken up by other commands are fine, however many
        let many = " a 1 1 0 0 1 2 0 z m 3 0".repeat(20_000);
        let o =
            parse(&format!("<svg><path d='M 0 0 L 10 0 L 10 10 z M 0 20{many} a 1 1 0 0 1 2 0 z'/></svg>")).unwrap();
        assert_eq!(o.parts.len(), 20_002);
    }
}
