//! One tile of a tiled 3D packing ([`crate::tiles`]): the 3D front in the tile's region,
//! grown from the halo of spheres its neighbours already placed. The halo spheres are
//! fixed obstacles and the first fronts; new spheres have their centres in the region.

use super::front::Front;
use super::params::Af3dParams;
use super::stats::Af3dPacking;
use super::Field;
use crate::error::CoreError;
use crate::progress::Progress;
use crate::psd::Psd;
use crate::tiles::Region;
use crate::Rng;
use rand::Rng as _;

/// Random draws in the region for a first seed where its centre has no room.
const SEED_DRAWS: usize = 4096;

/// Pack one tile: spheres centred in `region` of `field`, following `psd`, grown from the
/// fixed `halo` spheres `[x, y, z, r]` (none: from a seed in the region, as a whole run
/// starts). The result holds the tile's own spheres: those centred in `owned` (within
/// `region`). An empty tile (no sphere fits in its part of the container) is not an error.
#[allow(clippy::too_many_arguments)] // the tile's geometry, its halo and the run's settings
pub fn pack_tile<F: Field<3> + ?Sized>(
    field: &F,
    psd: &Psd,
    params: &Af3dParams,
    region: Region<3>,
    owned: Region<3>,
    halo: &[[f64; 4]],
    rng: &mut Rng,
    progress: &dyn Progress,
) -> Result<Af3dPacking, CoreError> {
    if psd.dimension() != 3 {
        return Err(CoreError::param("dimension", "the 3D advancing front packs spheres: dimension must be 3"));
    }
    params.validate()?;
    let mut st = Front::new(field, psd, params);
    // the grid over the region and its halo, not the whole container
    let reach = crate::tiles::HALO_WIDTH_RMAX * psd.r_max() + 2.0 * psd.r_max();
    st.grid =
        super::grid::SphereGrid::new(region.lo.map(|x| x - reach), region.hi.map(|x| x + reach), 2.0 * psd.r_max());
    st.region = Some(region);
    for h in halo {
        st.insert([h[0], h[1], h[2]], h[3], f64::NEG_INFINITY);
    }
    st.fixed = halo.len();
    let centre = region.centre();
    st.seed = centre;
    if halo.is_empty() {
        let mut start = (st.field.exact_distance(&centre) >= psd.r_max()).then_some(centre);
        for _ in 0..SEED_DRAWS {
            if start.is_some() {
                break;
            }
            let p: [f64; 3] =
                std::array::from_fn(|a| region.lo[a] + rng.random::<f64>() * (region.hi[a] - region.lo[a]));
            if st.field.exact_distance(&p) >= psd.r_min() && region.contains(&p) {
                start = Some(p);
            }
        }
        if let Some(p) = start {
            st.start_at(p, psd, rng);
            st.seed = centre;
        }
    }
    let mut cancelled = st.run(psd, rng, progress);
    if params.reseed && !cancelled {
        cancelled = st.reseed(psd, rng, progress);
    }
    let p = st.finish(cancelled);
    let (centers, radii) =
        p.centers.iter().zip(&p.radii).filter(|(c, _)| owned.contains(c)).map(|(c, r)| (*c, *r)).unzip();
    Ok(Af3dPacking { centers, radii, ..p })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain3::Box3;
    use crate::field::Field3;
    use crate::progress::NoProgress;
    use crate::psd::{Basis, PsdSpec, RadiusDistribution};
    use crate::rng_from_seed;

    #[test]
    fn two_tiles_meet_without_overlap() {
        let b = Box3::new([0.0; 3], [1.0, 0.5, 0.5]).unwrap();
        let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.02, max: 0.04 }, basis: Basis::Number };
        let psd = Psd::new(spec, 3).unwrap();
        let params = Af3dParams::default();
        let left = Region { lo: [0.0; 3], hi: [0.5, 0.5, 0.5], closed: [false, true, true] };
        let wide = Region { hi: [0.62, 0.5, 0.5], ..left };
        let a = pack_tile(&Field3(&b), &psd, &params, wide, left, &[], &mut rng_from_seed(1), &NoProgress).unwrap();
        let halo: Vec<[f64; 4]> =
            a.centers.iter().zip(&a.radii).filter(|(c, _)| c[0] > 0.4).map(|(c, r)| [c[0], c[1], c[2], *r]).collect();
        let right = Region { lo: [0.5, 0.0, 0.0], hi: [1.0, 0.5, 0.5], closed: [true; 3] };
        let c = pack_tile(&Field3(&b), &psd, &params, right, right, &halo, &mut rng_from_seed(2), &NoProgress).unwrap();
        assert!(a.centers.iter().all(|p| left.contains(p)) && c.centers.iter().all(|p| right.contains(p)));
        let s: Vec<([f64; 3], f64)> =
            a.centers.iter().zip(&a.radii).chain(c.centers.iter().zip(&c.radii)).map(|(p, r)| (*p, *r)).collect();
        for i in 0..s.len() {
            let (p, r) = s[i];
            assert!((0..3).all(|k| p[k] >= r - 1e-9 && p[k] <= [1.0, 0.5, 0.5][k] - r + 1e-9));
            for &(q, rq) in &s[i + 1..] {
                let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
                assert!(d >= r + rq - 1e-9);
            }
        }
        let solid: f64 = s.iter().map(|(_, r)| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3)).sum();
        assert!(solid / 0.25 > 0.5, "{}", solid / 0.25);
    }
}
