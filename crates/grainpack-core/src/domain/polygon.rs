//! Polygonal containers with holes, answered by an adaptive distance field.
//!
//! A [`PolygonDomain`] is one or more parts of an [`Outline`]; the advancing front packs
//! each connected component on its own ([`PolygonDomain::components`]), other packers may
//! take the whole set at once.

use super::adf::{Adf, AdfParams, AdfStats};
use super::outline::{ring_signed_area, Outline, PolygonWithHoles};
use super::segments::{SegmentTree, Segments};
use super::Domain2;
use crate::error::CoreError;
use crate::geometry::{Aabb2, DVec2};

/// Width of the exact-distance band in units of the largest radius: the packer compares
/// distances with at most `r_c + 2 r_new` (a neighbourhood's reach), below `3 r_max`.
pub const EXACT_BAND_RADII: f64 = 3.0;

/// A polygon with holes (or several), with its distance field.
#[derive(Debug, Clone)]
pub struct PolygonDomain {
    outline: Outline,
    segs: Segments,
    adf: Adf,
    area: f64,
    bbox: Aabb2,
    centroid: DVec2,
    params: AdfParams,
    /// Exact distances beyond the field's band too ([`PolygonDomain::exact_everywhere`]).
    far_tree: Option<SegmentTree>,
}

/// Area-weighted centroid of a part (holes subtracted).
fn centroid(part: &PolygonWithHoles) -> (DVec2, f64) {
    let mut m = DVec2::ZERO;
    let mut a = 0.0;
    for ring in part.rings() {
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            let c = p.perp_dot(q);
            a += 0.5 * c;
            m += (p + q) * c / 6.0;
        }
    }
    (if a != 0.0 { m / a } else { DVec2::ZERO }, a)
}

impl PolygonDomain {
    /// A domain from a normalised, validated outline; `r_min` and `r_max` are the
    /// radius range of every particle the packer may place (the distance field is exact
    /// up to [`EXACT_BAND_RADII`]` * r_max` from the boundary).
    pub fn new(outline: Outline, r_min: f64, r_max: f64) -> Result<Self, CoreError> {
        if !(r_min > 0.0 && r_max >= r_min && r_max.is_finite()) {
            return Err(CoreError::param("radii", format!("need 0 < r_min <= r_max, got {r_min} and {r_max}")));
        }
        outline.validate().map_err(|e| CoreError::Domain(e.to_string()))?;
        Self::with_params(outline, AdfParams { r_min, band: EXACT_BAND_RADII * r_max, max_level: None })
    }

    /// A domain with explicit distance-field parameters.
    pub fn with_params(outline: Outline, params: AdfParams) -> Result<Self, CoreError> {
        let segs = Segments::from_rings(outline.parts.iter().flat_map(|p| p.rings()));
        let bbox = segs.bounding_box().ok_or_else(|| CoreError::Domain("the outline has no segment".into()))?;
        let area = outline.area();
        if area.is_nan() || area <= 0.0 {
            return Err(CoreError::Domain(format!("the outline has no area ({area})")));
        }
        let (m, a) =
            outline.parts.iter().map(centroid).fold((DVec2::ZERO, 0.0), |(m, a), (c, ai)| (m + c * ai, a + ai));
        let adf = Adf::build(&segs, params);
        Ok(PolygonDomain { outline, segs, adf, area, bbox, centroid: m / a, params, far_tree: None })
    }

    /// The same domain answering exact distances everywhere: beyond the field's band the
    /// distance comes from an R*-tree over the segments instead of the field's lower
    /// bound (for packers that follow the distance deep inside the container).
    pub fn exact_everywhere(mut self) -> Self {
        self.far_tree = Some(SegmentTree::new(&self.segs));
        self
    }

    /// Each part as a domain of its own (its distance field built on its own).
    pub fn components(&self) -> Result<Vec<PolygonDomain>, CoreError> {
        if self.outline.parts.len() == 1 {
            return Ok(vec![self.clone()]);
        }
        Self::split_params(&self.outline, self.params)
    }

    /// The parts of a normalised, validated outline as domains of their own, without
    /// building the whole outline's field; the fields are built in parallel.
    pub fn split(outline: &Outline, r_min: f64, r_max: f64) -> Result<Vec<PolygonDomain>, CoreError> {
        if !(r_min > 0.0 && r_max >= r_min && r_max.is_finite()) {
            return Err(CoreError::param("radii", format!("need 0 < r_min <= r_max, got {r_min} and {r_max}")));
        }
        outline.validate().map_err(|e| CoreError::Domain(e.to_string()))?;
        Self::split_params(outline, AdfParams { r_min, band: EXACT_BAND_RADII * r_max, max_level: None })
    }

    fn split_params(outline: &Outline, params: AdfParams) -> Result<Vec<PolygonDomain>, CoreError> {
        use rayon::prelude::*;
        outline
            .parts
            .par_iter()
            .with_max_len(1)
            .map(|p| PolygonDomain::with_params(Outline { parts: vec![p.clone()] }, params))
            .collect()
    }

    /// The outline.
    pub fn outline(&self) -> &Outline {
        &self.outline
    }

    /// The boundary segments.
    pub fn segments(&self) -> &Segments {
        &self.segs
    }

    /// Statistics of the distance field.
    pub fn field_stats(&self) -> &AdfStats {
        self.adf.stats()
    }

    /// Bytes held (field and segments).
    pub fn memory_bytes(&self) -> usize {
        self.adf.stats().memory_bytes + self.segs.memory_bytes()
    }

    /// Number of holes over all parts.
    pub fn hole_count(&self) -> usize {
        self.outline.parts.iter().map(|p| p.holes.len()).sum()
    }

    /// A point inside each hole of the domain (one per hole), for packers that must
    /// not treat a void around a hole as fillable.
    pub fn hole_points(&self) -> Vec<(DVec2, f64)> {
        let mut pts = Vec::new();
        for part in &self.outline.parts {
            for hole in &part.holes {
                if let Some(p) = point_inside_ring(hole) {
                    pts.push((p, ring_signed_area(hole).abs()));
                }
            }
        }
        pts
    }
}

/// A point strictly inside a simple ring: the midpoint of the widest interior span of a
/// horizontal line through the ring's vertical middle (or the first vertex row that
/// gives one).
fn point_inside_ring(ring: &[DVec2]) -> Option<DVec2> {
    let (lo, hi) = ring.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| (l.min(p.y), h.max(p.y)));
    if hi.is_nan() || lo.is_nan() || hi <= lo || ring_signed_area(ring) == 0.0 {
        return None;
    }
    for k in 1..16 {
        // try heights that avoid the vertices
        let y = lo + (hi - lo) * (0.5 + 0.37 * (k as f64 - 1.0) / 16.0 * if k % 2 == 0 { 1.0 } else { -1.0 });
        let mut xs: Vec<f64> = Vec::new();
        let n = ring.len();
        for i in 0..n {
            let (p, q) = (ring[i], ring[(i + 1) % n]);
            if (p.y > y) != (q.y > y) {
                xs.push(p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y));
            }
        }
        xs.sort_by(f64::total_cmp);
        let best = xs.chunks_exact(2).max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])));
        if let Some(w) = best {
            if w[1] > w[0] {
                return Some(DVec2::new(0.5 * (w[0] + w[1]), y));
            }
        }
    }
    None
}

impl Domain2 for PolygonDomain {
    #[inline]
    fn signed_distance(&self, p: DVec2) -> f64 {
        let d = self.adf.signed_distance(&self.segs, p);
        match &self.far_tree {
            Some(t) if d >= self.params.band => t.signed_distance(&self.segs, p),
            _ => d,
        }
    }
    fn bounding_box(&self) -> Aabb2 {
        self.bbox
    }
    fn area(&self) -> f64 {
        self.area
    }
    fn default_seed(&self) -> Option<DVec2> {
        (self.signed_distance(self.centroid) > 0.0).then_some(self.centroid)
    }
    fn kind(&self) -> &'static str {
        "polygon"
    }
    fn hole_points(&self) -> Vec<(DVec2, f64)> {
        PolygonDomain::hole_points(self)
    }
    fn as_polygon(&self) -> Option<&PolygonDomain> {
        Some(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plate() -> Outline {
        let mut o = Outline::single(
            vec![DVec2::new(0.0, 0.0), DVec2::new(60.0, 0.0), DVec2::new(60.0, 30.0), DVec2::new(0.0, 30.0)],
            vec![
                vec![DVec2::new(10.0, 10.0), DVec2::new(20.0, 10.0), DVec2::new(20.0, 20.0), DVec2::new(10.0, 20.0)],
                vec![DVec2::new(35.0, 8.0), DVec2::new(50.0, 15.0), DVec2::new(35.0, 22.0)],
            ],
        );
        o.normalize();
        o
    }

    #[test]
    fn plate_with_two_holes() {
        let d = PolygonDomain::new(plate(), 0.15, 0.45).unwrap();
        assert!((d.area() - (1800.0 - 100.0 - 105.0)).abs() < 1e-9);
        assert_eq!(d.hole_count(), 2);
        let hp = d.hole_points();
        assert_eq!(hp.len(), 2);
        for (p, a) in hp {
            assert!(d.signed_distance(p) < 0.0);
            assert!(a == 100.0 || a == 105.0);
        }
        assert!(
            (d.signed_distance(DVec2::new(5.0, 5.0)) - 5.0).abs() < 1e-12
                || d.signed_distance(DVec2::new(5.0, 5.0)) >= 1.35
        );
        assert!((d.signed_distance(DVec2::new(9.5, 15.0)) - 0.5).abs() < 1e-12);
        assert!((d.signed_distance(DVec2::new(15.0, 15.0)) + 5.0).abs() < 5.0);
        assert!(d.signed_distance(DVec2::new(-1.0, 15.0)) < 0.0);
        assert!(d.default_seed().is_some());
        assert!(d.field_stats().nodes > 1);
        // exact everywhere: deep inside too
        let e = d.clone().exact_everywhere();
        for p in [DVec2::new(30.0, 15.0), DVec2::new(5.0, 25.0), DVec2::new(55.0, 3.0)] {
            assert_eq!(e.signed_distance(p), e.segments().brute_force_signed_distance(p));
        }
    }

    #[test]
    fn components_are_the_parts() {
        let mut o = plate();
        let mut second = plate().parts[0].clone();
        for p in second.outer.iter_mut().chain(second.holes.iter_mut().flatten()) {
            p.x += 100.0;
        }
        o.parts.push(second);
        let d = PolygonDomain::new(o, 0.15, 0.45).unwrap();
        let cs = d.components().unwrap();
        assert_eq!(cs.len(), 2);
        assert!((cs[0].area() + cs[1].area() - d.area()).abs() < 1e-9);
        assert!(cs[1].bounding_box().min.x >= 100.0);
    }
}
