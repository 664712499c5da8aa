//! Checks shared by the integration tests: the invariants of a 2D packing.

use grainpack_core::domain::Domain2;
use grainpack_core::pack2d::Packing2;
use grainpack_core::psd::Psd;
use grainpack_core::tolerance::OVERLAP_REL;

/// No overlap beyond the collision tolerance, every disk inside `dom` (radii may go down
/// to `r_lo`), a consistent contact mesh whose polygons and outer loop account for every
/// edge side.
pub fn check_packing_with(p: &Packing2, dom: &dyn Domain2, psd: &Psd, r_lo: f64) -> Result<(), String> {
    let eps = psd.r_min() * OVERLAP_REL;
    let n = p.centers.len();
    if n < 2 {
        return Err(format!("only {n} particles"));
    }
    for i in 0..n {
        let (c, r) = (p.centers[i], p.radii[i]);
        if !(r >= r_lo && r <= psd.r_max()) {
            return Err(format!("radius {r} outside [{}, {}]", r_lo, psd.r_max()));
        }
        if dom.signed_distance(c) < r - eps {
            return Err(format!("particle {i} crosses the boundary by {}", r - dom.signed_distance(c)));
        }
    }
    // brute force overlap check on sorted x (sweep)
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&a, &b| p.centers[a].x.total_cmp(&p.centers[b].x));
    let rmax = psd.r_max();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if p.centers[j].x - p.centers[i].x > 2.0 * rmax {
                break;
            }
            let gap = (p.centers[i] - p.centers[j]).length() - (p.radii[i] + p.radii[j]);
            if gap < -eps {
                return Err(format!("particles {i} and {j} overlap by {}", -gap));
            }
        }
    }
    p.mesh.check(&p.centers)?;
    // every particle is a mesh vertex with at least one contact
    for v in 0..n as u32 {
        if p.mesh.degree(v) == 0 {
            return Err(format!("particle {v} has no contact in the mesh"));
        }
    }
    // polygons tile what they claim: each bounded edge side appears exactly once
    let mut sides = 0usize;
    for (_, f) in p.mesh.faces() {
        sides += f.sides();
        if !(f.porosity() >= 0.0 && f.porosity() < 1.0) {
            return Err(format!("polygon porosity {}", f.porosity()));
        }
    }
    let outer: usize =
        (0..n as u32).map(|v| p.mesh.star(v).iter().filter(|e| e.face == grainpack_core::mesh::OUTER).count()).sum();
    if sides + outer != 2 * p.mesh.edge_count() {
        return Err(format!("{sides} polygon sides + {outer} outer-loop edges != 2 x {} edges", p.mesh.edge_count()));
    }
    Ok(())
}

/// [`check_packing_with`] with radii in the distribution's range.
#[allow(dead_code)]
pub fn check_packing(p: &Packing2, dom: &dyn Domain2, psd: &Psd) -> Result<(), String> {
    check_packing_with(p, dom, psd, psd.r_min())
}
