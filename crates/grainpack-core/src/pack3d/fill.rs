//! Filling the holes of a finished packing with given radii: every sphere of the packing
//! (or every one near given points) is a front, and at each front the largest of the
//! spare radii that still finds a place tangent to it (to three spheres, or two and the
//! wall, as the front places them) goes there, until no spare radius fits. The compaction
//! ([`crate::compact`]) puts back the spheres it removed at jamming this way, into the
//! holes their leaving and the relaxation opened.

use super::front::{Front, Placement};
use super::grid::SphereGrid;
use super::params::{Af3dParams, Ranking3};
use super::Field;
use crate::psd::RadiusBalance;
use rayon::prelude::*;

/// A fill near removed spheres: the fronts are the spheres centred within the removed
/// sphere's radius plus this many largest radii of its centre (its cage, and what the
/// relaxation moved into its hole since).
const AROUND_REACH_RMAX: f64 = 1.5;
/// A placement lies within two largest radii of its front, and what it may overlap within
/// two more: a fill near removed spheres holds only the spheres within this many largest
/// radii of a front's reach (new spheres are no fronts there, so nothing farther matters).
const AROUND_KEEP_RMAX: f64 = 4.0;

/// Place as many of the `spare` radii (any order; those placed are taken out, the rest
/// left ascending) as fit in the holes of the packing of `centers` and `radii` in `field`,
/// each with no overlap beyond the front's tolerance, inside the container and allowed by
/// `balance` (which records it). With `around`, the holes left by spheres `(centre,
/// radius)` that went: only the spheres around them are fronts, and the spheres placed are
/// not; empty: every sphere is a front, the placed ones too. Returns the new spheres
/// `(centre, radius)` in placement order: the same for the same input.
///
/// ```
/// use grainpack_core::domain3::Box3;
/// use grainpack_core::field::Field3;
/// use grainpack_core::pack3d::{fill_holes, Af3dParams};
/// use grainpack_core::psd::RadiusBalance;
/// // eight spheres of radius 0.25 in the corners of a unit cube leave its centre free
/// let cube = Box3::new([0.0; 3], [1.0; 3]).unwrap();
/// let centers: Vec<[f64; 3]> = (0..8)
///     .map(|k| [0.25 + 0.5 * (k & 1) as f64, 0.25 + 0.5 * (k >> 1 & 1) as f64, 0.25 + 0.5 * (k >> 2) as f64])
///     .collect();
/// let mut spare = vec![0.2, 0.15];
/// let mut any = RadiusBalance::unlimited();
/// let new = fill_holes(&Field3(&cube), &centers, &[0.25; 8], &mut spare, &[], &mut any, &Af3dParams::default());
/// // the largest that fits in the central hole (a sphere of (√3 − 1)/4 ≈ 0.183 at the
/// // centre) is 0.15, placed tangent to four of the eight; 0.2 fits nowhere
/// assert_eq!(new.len(), 1);
/// assert_eq!(new[0].1, 0.15);
/// let off_centre = new[0].0.iter().map(|&x| (x - 0.5) * (x - 0.5)).sum::<f64>().sqrt();
/// assert!(off_centre < 0.07, "{off_centre}");
/// assert_eq!(spare, [0.2]);
/// ```
pub fn fill_holes<F: Field<3> + ?Sized>(
    field: &F,
    centers: &[[f64; 3]],
    radii: &[f64],
    spare: &mut Vec<f64>,
    around: &[([f64; 3], f64)],
    balance: &mut RadiusBalance,
    params: &Af3dParams,
) -> Vec<([f64; 3], f64)> {
    spare.sort_by(f64::total_cmp);
    let Some(&r_min) = spare.first() else {
        return Vec::new();
    };
    let r_max = radii.iter().chain(spare.iter()).copied().fold(r_min, f64::max);
    // a hole is best filled by the sphere that touches the most of its walls
    let params = Af3dParams { ranking: Ranking3::Contacts, scan_helper: false, ..params.clone() };
    let mut st = Front::for_radii(field, r_min, r_max, &params);
    let local = !around.is_empty();
    let (fronts, kept) = if local { near(field, centers, around, r_max) } else { (Vec::new(), Vec::new()) };
    // (in a local fill the spheres kept, renumbered; the fronts by their new numbers)
    let held: Vec<u32> = (0..centers.len() as u32).filter(|&i| !local || kept[i as usize]).collect();
    st.insert_all(held.iter().map(|&i| (centers[i as usize], radii[i as usize])).collect());
    let given = st.spheres.len();
    if local {
        // (the spheres held are numbered in order: a front's number is its rank among them)
        st.fronts = fronts.iter().map(|f| held.partition_point(|h| h < f) as u32).collect();
    }
    // most fronts have no room even for the smallest spare radius: they go at once, found
    // in parallel (the spare radii only grow and the room only shrinks as the fill goes)
    let all: Vec<u32> = st.fronts.drain(..).collect();
    let room = st.rooms(&all, r_min);
    st.fronts = all.iter().zip(&room).filter(|(_, &ok)| ok).map(|(&f, _)| f).collect();
    'fronts: while let Some(cur) = st.fronts.pop_front() {
        loop {
            // the smallest spare radius the balance allows (none: none is allowed until a
            // sphere is put back, so the fill is done)
            let Some(first) = balance.smallest_allowed(spare) else { break 'fronts };
            if st.place(cur, spare[first], true).is_none() {
                break;
            }
            // fitting is monotone in the radius: the largest spare radius that fits, by
            // bisection (`lo` fits, `hi` does not or is past the end)
            let (mut lo, mut hi) = (first, spare.len());
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if st.place(cur, spare[mid], true).is_some() {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            // (`first` is allowed and fits: so does one at or below `lo`)
            let Some(k) = balance.largest_allowed(spare, lo) else { break };
            // (the best of the valid places: one exists, the bisection found it)
            let Some(Placement { p, lower, .. }) = st.place(cur, spare[k], false) else {
                break;
            };
            let r = spare.remove(k);
            balance.put_back(r);
            st.insert_at_head(cur, p, r, lower);
            if local {
                // (a placed sphere is no front in a local fill: its placements could reach
                // spheres the fill does not hold)
                st.fronts.pop_back();
            }
        }
    }
    st.spheres[given..].iter().map(|s| ([s[0], s[1], s[2]], s[3])).collect()
}

/// For a fill around the holes `around`: the spheres that are its fronts (ascending), and
/// per sphere whether the fill holds it.
fn near<F: Field<3> + ?Sized>(
    field: &F,
    centers: &[[f64; 3]],
    around: &[([f64; 3], f64)],
    r_max: f64,
) -> (Vec<u32>, Vec<bool>) {
    let (lo, hi) = field.bounds();
    let reach_of = |r: f64| r + AROUND_REACH_RMAX * r_max;
    let widest = around.iter().map(|a| reach_of(a.1)).fold(0.0, f64::max) + AROUND_KEEP_RMAX * r_max;
    let mut holes = SphereGrid::new(lo, hi, widest);
    for (k, (c, _)) in around.iter().enumerate() {
        holes.insert(k as u32, c);
    }
    let cell = field.periodicity();
    // (per sphere: whether it is a front, and whether the fill holds it)
    let marks: Vec<(bool, bool)> = centers
        .par_iter()
        .map(|c| {
            let (mut front, mut keep) = (false, false);
            let mut visit = |q: &[f64; 3]| {
                holes.for_each_near(q, widest, |k| {
                    let (p, r) = around[k as usize];
                    let d2 = (0..3).map(|a| (q[a] - p[a]).powi(2)).sum::<f64>();
                    let reach = reach_of(r);
                    front |= d2 < reach * reach;
                    let far = reach + AROUND_KEEP_RMAX * r_max;
                    keep |= d2 < far * far;
                });
            };
            visit(c);
            // (in a periodic cell, the holes across the faces too; every sphere is held there)
            cell.for_each_image(c, widest, |q| visit(&q));
            (front, keep || cell.is_periodic())
        })
        .collect();
    let fronts = marks.iter().enumerate().filter(|(_, m)| m.0).map(|(i, _)| i as u32).collect();
    (fronts, marks.into_iter().map(|m| m.1).collect())
}

/// [`fill_holes`] in a container with the front's settings, for the compaction.
pub struct FrontFill<'a, F: Field<3> + ?Sized> {
    pub field: &'a F,
    pub params: &'a Af3dParams,
}

impl<F: Field<3> + ?Sized> crate::compact::HoleFill<3> for FrontFill<'_, F> {
    fn fill(
        &self,
        centers: &[[f64; 3]],
        radii: &[f64],
        spare: &mut Vec<f64>,
        around: &[([f64; 3], f64)],
        balance: &mut RadiusBalance,
    ) -> Vec<([f64; 3], f64)> {
        fill_holes(self.field, centers, radii, spare, around, balance, self.params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain3::Box3;
    use crate::field::Field3;
    use crate::progress::NoProgress;
    use crate::psd::{Basis, Psd, PsdSpec, RadiusDistribution};
    use crate::rng_from_seed;
    use crate::tolerance::OVERLAP_REL;

    /// Spheres `(centre, radius)`.
    type Spheres = Vec<([f64; 3], f64)>;

    /// A front's packing of a box of side 8 with every fifth sphere taken out.
    fn holed() -> (Box3, Vec<[f64; 3]>, Vec<f64>, Spheres) {
        let b = Box3::new([0.0; 3], [8.0; 3]).unwrap();
        let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.5, max: 1.0 }, basis: Basis::Number };
        let psd = Psd::new(spec, 3).unwrap();
        let p =
            super::super::pack(&Field3(&b), &psd, &Af3dParams::default(), &mut rng_from_seed(5), &NoProgress).unwrap();
        let (mut c, mut r, mut gone) = (Vec::new(), Vec::new(), Vec::new());
        for (i, (ci, &ri)) in p.centers.iter().zip(&p.radii).enumerate() {
            if i % 5 == 2 {
                gone.push((*ci, ri));
            } else {
                c.push(*ci);
                r.push(ri);
            }
        }
        (b, c, r, gone)
    }

    fn assert_valid(c: &[[f64; 3]], r: &[f64], new: &[([f64; 3], f64)]) {
        let eps = 0.5 * OVERLAP_REL * 1.01;
        let all: Vec<([f64; 3], f64)> = c.iter().copied().zip(r.iter().copied()).chain(new.iter().copied()).collect();
        for (k, &(p, rp)) in new.iter().enumerate() {
            assert!((0..3).all(|a| p[a] >= rp - eps && p[a] <= 8.0 - rp + eps), "new sphere {k} crosses the wall");
            for &(q, rq) in &all {
                if q == p {
                    continue;
                }
                let d = (0..3).map(|a| (p[a] - q[a]).powi(2)).sum::<f64>().sqrt();
                assert!(d >= rp + rq - eps, "new sphere {k} overlaps by {}", rp + rq - d);
            }
        }
    }

    #[test]
    fn the_removed_go_back_without_overlap_anywhere_and_around_their_holes() {
        let (b, c, r, gone) = holed();
        let field = Field3(&b);
        let radii: Vec<f64> = gone.iter().map(|g| g.1).collect();
        let mut spare = radii.clone();
        let all = fill_holes(&field, &c, &r, &mut spare, &[], &mut RadiusBalance::unlimited(), &Af3dParams::default());
        assert!(all.len() > gone.len() / 2, "{} of {} back", all.len(), gone.len());
        assert_eq!(all.len() + spare.len(), gone.len());
        assert_valid(&c, &r, &all);
        let mut spare = radii;
        let local =
            fill_holes(&field, &c, &r, &mut spare, &gone, &mut RadiusBalance::unlimited(), &Af3dParams::default());
        assert!(local.len() > gone.len() / 2, "{} of {} back", local.len(), gone.len());
        assert_valid(&c, &r, &local);
        // the same input, the same spheres
        let mut again: Vec<f64> = gone.iter().map(|g| g.1).collect();
        let twice =
            fill_holes(&field, &c, &r, &mut again, &gone, &mut RadiusBalance::unlimited(), &Af3dParams::default());
        assert_eq!(local, twice);
    }

    /// A container as `F` is, less its cheap floor of the distance (`F`'s answers
    /// otherwise), counting the floors it hides.
    struct NoFloor<'a, F: Field<3>>(&'a F, std::sync::atomic::AtomicUsize);

    impl<F: Field<3>> Field<3> for NoFloor<'_, F> {
        fn sdf(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
            self.0.sdf(p)
        }
        fn sdf_exact(&self, p: &[f64; 3]) -> (f64, [f64; 3]) {
            self.0.sdf_exact(p)
        }
        fn sdf_within(&self, p: &[f64; 3], reach: f64) -> (f64, [f64; 3]) {
            self.0.sdf_within(p, reach)
        }
        fn sdf_capped(&self, p: &[f64; 3], cap: f64) -> (f64, [f64; 3]) {
            self.0.sdf_capped(p, cap)
        }
        fn sdf_floor(&self, p: &[f64; 3]) -> Option<f64> {
            if self.0.sdf_floor(p).is_some() {
                self.1.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            }
            None
        }
        fn lipschitz(&self) -> f64 {
            self.0.lipschitz()
        }
        fn bounds(&self) -> ([f64; 3], [f64; 3]) {
            self.0.bounds()
        }
        fn measure(&self) -> f64 {
            self.0.measure()
        }
    }

    /// The mesh's floor of the wall distance (kept for spheres deep inside instead of the
    /// exact distance) changes no sphere of a front or of a fill: every test of a kept
    /// distance is a bound.
    #[test]
    fn the_wall_floor_changes_no_placement() {
        let mut m = crate::domain3::tests::icosphere(4.0, 3);
        m.check_and_repair(false).unwrap();
        let mesh = crate::domain3::MeshSdf::build(m, 48, 1.5, true);
        let (with, without) = (Field3(&mesh), NoFloor(&Field3(&mesh), Default::default()));
        let spec = PsdSpec { distribution: RadiusDistribution::Uniform { min: 0.15, max: 0.3 }, basis: Basis::Number };
        let psd = Psd::new(spec, 3).unwrap();
        let params = Af3dParams::default();
        let a = super::super::pack(&with, &psd, &params, &mut rng_from_seed(3), &NoProgress).unwrap();
        let b = super::super::pack(&without, &psd, &params, &mut rng_from_seed(3), &NoProgress).unwrap();
        assert!(a.centers.len() > 1000);
        assert_eq!((&a.centers, &a.radii), (&b.centers, &b.radii));
        // every fifth sphere out, and back into the holes
        let keep = |i: usize| i % 5 != 2;
        let c: Vec<[f64; 3]> = a.centers.iter().enumerate().filter(|(i, _)| keep(*i)).map(|(_, c)| *c).collect();
        let r: Vec<f64> = a.radii.iter().enumerate().filter(|(i, _)| keep(*i)).map(|(_, r)| *r).collect();
        let gone: Spheres =
            a.centers.iter().zip(&a.radii).enumerate().filter(|(i, _)| !keep(*i)).map(|(_, (c, r))| (*c, *r)).collect();
        let fill = |f: &dyn Fn(&mut Vec<f64>) -> Spheres| f(&mut gone.iter().map(|g| g.1).collect());
        let x = fill(&|s| fill_holes(&with, &c, &r, s, &gone, &mut RadiusBalance::unlimited(), &params));
        let y = fill(&|s| fill_holes(&without, &c, &r, s, &gone, &mut RadiusBalance::unlimited(), &params));
        assert!(x.len() > gone.len() / 4, "{} of {} back", x.len(), gone.len());
        assert_eq!(x, y);
        let hidden = without.1.load(std::sync::atomic::Ordering::Relaxed);
        assert!(hidden > 1000, "only {hidden} floors");
    }

    /// The fronts without room are found in parallel: the same spheres on one, two and
    /// three threads, around the holes and everywhere, with a balance that lets the
    /// smallest allowed radius go down and up as spheres come back.
    #[test]
    fn a_fill_does_not_depend_on_the_thread_count() {
        let (b, c, r, gone) = holed();
        let field = Field3(&b);
        let go = |threads: usize, around: &[([f64; 3], f64)]| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut balance = RadiusBalance::new(&r, 3, 8, 1.0);
                for g in &gone {
                    balance.removed(g.1);
                }
                let mut spare: Vec<f64> = gone.iter().map(|g| g.1).collect();
                let new = fill_holes(&field, &c, &r, &mut spare, around, &mut balance, &Af3dParams::default());
                (new, spare)
            })
        };
        for around in [&gone[..], &[]] {
            let one = go(1, around);
            assert!(one.0.len() > 10, "{} back", one.0.len());
            assert_valid(&c, &r, &one.0);
            assert_eq!(one, go(2, around));
            assert_eq!(one, go(3, around));
        }
    }

    #[test]
    fn the_balance_holds_back_the_small_end() {
        let (b, c, r, gone) = holed();
        let field = Field3(&b);
        let mut balance = RadiusBalance::new(&r, 3, 4, 0.0);
        for g in &gone {
            balance.removed(g.1);
        }
        let mut spare: Vec<f64> = gone.iter().map(|g| g.1).collect();
        let free = fill_holes(
            &field,
            &c,
            &r,
            &mut spare.clone(),
            &[],
            &mut RadiusBalance::unlimited(),
            &Af3dParams::default(),
        );
        let held = fill_holes(&field, &c, &r, &mut spare, &[], &mut balance, &Af3dParams::default());
        assert!(held.len() < free.len(), "{} held, {} free", held.len(), free.len());
        assert_valid(&c, &r, &held);
    }
}
