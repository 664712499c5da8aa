use super::*;
use proptest::prelude::*;

fn field(rows: &[&str]) -> SolidField {
    let height = rows.len();
    let width = rows[0].len();
    let values = rows.iter().flat_map(|r| r.chars().map(|c| if c == '#' { 127.5 } else { -127.5 })).collect();
    SolidField { width, height, values }
}

fn binary(width: usize, bits: &[bool]) -> SolidField {
    let height = bits.len() / width;
    SolidField { width, height, values: bits.iter().map(|&b| if b { 127.5 } else { -127.5 }).collect() }
}

/// The area marching squares implies for a binary image (crossings at edge midpoints,
/// concave corners through the cell centre), cell by cell from the corner pattern,
/// independent of the tracing.
fn implied_area(f: &SolidField, conn: Connectivity) -> f64 {
    let (w, h) = (f.width as isize, f.height as isize);
    let s = |i: isize, j: isize| i >= 0 && j >= 0 && i < w && j < h && f.values[(j * w + i) as usize] > 0.0;
    let mut a = 0.0;
    for cy in 0..=h {
        for cx in 0..=w {
            let c = [s(cx - 1, cy), s(cx, cy), s(cx, cy - 1), s(cx - 1, cy - 1)];
            let n = c.iter().filter(|&&x| x).count();
            a += match n {
                0 => 0.0,
                1 => 0.125,
                3 => 0.75,
                4 => 1.0,
                _ if c[0] == c[2] => {
                    if conn == Connectivity::SolidEight {
                        0.75
                    } else {
                        0.25
                    }
                }
                _ => 0.5,
            };
        }
    }
    a
}

#[test]
fn single_pixel_is_a_diamond() {
    let o = trace(&field(&["#"]), 2.0);
    assert_eq!(o.parts.len(), 1);
    let ring = &o.parts[0].outer;
    assert_eq!(ring.len(), 4);
    assert!((o.area() - 0.5 * 4.0).abs() < 1e-12);
    // Its vertices are the midpoints of the pixel's sides: (0, 1), (1, 0), (2, 1), (1, 2).
    for p in ring {
        assert!(
            p == &DVec2::new(1.0, 0.0)
                || p == &DVec2::new(2.0, 1.0)
                || p == &DVec2::new(1.0, 2.0)
                || p == &DVec2::new(0.0, 1.0),
            "{p}"
        );
    }
}

#[test]
fn straight_runs_are_one_segment_and_lie_on_pixel_boundaries() {
    // A 4x3 solid block in a 6x5 image: octagon with corners cut by 1/2 px.
    let f = field(&["......", ".####.", ".####.", ".####.", "......"]);
    let o = trace(&f, 1.0);
    assert_eq!(o.parts.len(), 1);
    assert_eq!(o.parts[0].outer.len(), 8);
    assert!((o.area() - (12.0 - 4.0 * 0.125)).abs() < 1e-12);
    let bb = o.bounding_box().unwrap();
    assert_eq!((bb.min, bb.max), (DVec2::new(1.0, 1.0), DVec2::new(5.0, 4.0)));
}

#[test]
fn border_pixels_close_on_the_image_edge_and_y_is_up() {
    // Solid top row of a 3x2 image: covers y in [1, 2].
    let o = trace(&field(&["###", "..."]), 1.0);
    let bb = o.bounding_box().unwrap();
    assert_eq!(bb.max.y, 2.0);
    assert_eq!(bb.min.y, 1.0);
    assert_eq!((bb.min.x, bb.max.x), (0.0, 3.0));
    assert!(ring_signed_area(&o.parts[0].outer) > 0.0);
}

#[test]
fn hole_belongs_to_its_component() {
    let f = field(&["#####", "#...#", "#.#.#", "#...#", "#####", ".....", "##..."]);
    let mut o = trace(&f, 1.0);
    assert_eq!(o.parts.len(), 3); // ring, island, bottom bar
    let ring = o.parts.iter().find(|p| !p.holes.is_empty()).unwrap();
    assert_eq!(ring.holes.len(), 1);
    assert!(ring_signed_area(&ring.holes[0]) < 0.0);
    o.normalize();
    o.validate().unwrap();
    assert!((o.area() - implied_area(&f, DEFAULT_CONNECTIVITY)).abs() < 1e-12);
}

#[test]
fn saddles_follow_the_connectivity() {
    let f = field(&["#.", ".#"]);
    assert_eq!(trace_with(&f, 1.0, Connectivity::SolidEight).parts.len(), 1);
    assert_eq!(trace_with(&f, 1.0, Connectivity::SolidFour).parts.len(), 2);
    assert_eq!(label_components(&f, Connectivity::SolidEight).1, 1);
    assert_eq!(label_components(&f, Connectivity::SolidFour).1, 2);
    // A pore diagonal: the pore pixels touch only at a corner; with solid 8-connected
    // the ring of solid around them stays one part with two holes.
    let g = field(&["####", "#.##", "##.#", "####"]);
    let o = trace_with(&g, 1.0, Connectivity::SolidEight);
    assert_eq!((o.parts.len(), o.parts[0].holes.len()), (1, 2));
    let o = trace_with(&g, 1.0, Connectivity::SolidFour);
    assert_eq!((o.parts.len(), o.parts[0].holes.len()), (1, 1));
}

#[test]
fn grey_values_place_the_contour_between_centres() {
    // Two pixels: 200 and 0 with iso-level 100 (relative: +100, -100) → crossing halfway;
    // +150 and -50 → 3/4 of the way from the solid centre.
    let f = SolidField { width: 2, height: 1, values: vec![150.0, -50.0] };
    let o = trace(&f, 1.0);
    let xmax = o.bounding_box().unwrap().max.x;
    assert!((xmax - (0.5 + 0.75)).abs() < 1e-6, "{xmax}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn binary_contours_are_valid_and_have_the_implied_area(
        w in 1usize..12,
        bits in proptest::collection::vec(any::<bool>(), 1..144),
        four in any::<bool>(),
    ) {
        let h = (bits.len() / w).max(1);
        let mut bits = bits;
        bits.resize(w * h, false);
        let f = binary(w, &bits);
        let conn = if four { Connectivity::SolidFour } else { Connectivity::SolidEight };
        let mut o = trace_with(&f, 1.0, conn);
        let (_, ncomp) = label_components(&f, conn);
        prop_assert_eq!(o.parts.len(), ncomp as usize);
        for p in &o.parts {
            prop_assert!(ring_signed_area(&p.outer) > 0.0);
            for hole in &p.holes {
                prop_assert!(ring_signed_area(hole) < 0.0);
            }
        }
        prop_assert!((o.area() - implied_area(&f, conn)).abs() < 1e-9);
        if ncomp > 0 {
            o.normalize();
            prop_assert!(o.validate().is_ok(), "{:?}", o.validate());
        }
    }

    #[test]
    fn grey_contours_are_valid(
        w in 1usize..10,
        vals in proptest::collection::vec(0u8..=255, 1..100),
    ) {
        let h = (vals.len() / w).max(1);
        let mut vals = vals;
        vals.resize(w * h, 0);
        let f = SolidField { width: w, height: h, values: vals.iter().map(|&v| v as f32 - 127.5).collect() };
        let (_, ncomp) = label_components(&f, DEFAULT_CONNECTIVITY);
        let mut o = trace(&f, 0.5);
        prop_assert_eq!(o.parts.len(), ncomp as usize);
        if ncomp > 0 {
            o.normalize();
            prop_assert!(o.validate().is_ok(), "{:?}", o.validate());
        }
    }
}
