//! The candidates of one front and one radius, and the best valid one.
//!
//! The circles of centres tangent to the front and each neighbour ([`FrontArcs`]) are
//! scanned in the neighbours' order (nearest first), in two halves (even and odd
//! neighbours) whose best candidates are merged. On each circle not covered by one
//! neighbour: the wall's crossings (near the wall) and the ends of the later neighbours'
//! arcs, each tested against the circle's arcs, then confirmed in space.

use super::arcs::{point, CircleArcs, FrontArcs, Part};
use super::overlap::{clear_of, inside, touching};
use super::wall::wall_points;
use super::Field;
use crate::spatial::Periodicity;
use crate::tiles::Region;

/// A wall candidate is refined only if its plane guess, as a sphere this much smaller
/// (relative to the radius), overlaps nothing and could still rank first: the guess is off
/// by the wall's curvature over a radius, far less.
const WALL_GUESS_SLACK: f64 = 0.25;

/// The numbers of one scan: the front `(c0, d0 = r0 + r)`, the radius, the tolerances and
/// the ranking (what a scan reads besides the field, the neighbours and their arcs).
#[derive(Debug, Clone, Copy)]
pub(super) struct ScanSpec {
    pub c0: [f64; 3],
    pub r: f64,
    pub d0: f64,
    /// The front's wall distance bound.
    pub w0: f64,
    pub eps: f64,
    /// Wall tangency tolerance.
    pub tol: f64,
    pub seed: [f64; 3],
    pub cell: Periodicity<3>,
    pub region: Option<Region<3>>,
    /// Whether the front is near enough the wall for wall candidates.
    pub near_wall: bool,
    /// Rank by contacts (most spheres touched), then by distance to the seed.
    pub contacts: bool,
    /// Stop at the first valid candidate.
    pub any: bool,
}

/// Everything one scan reads.
pub(super) struct Scan<'s, F: Field<3> + ?Sized> {
    pub field: &'s F,
    /// Neighbours `[x, y, z, r, wall distance bound]`, nearest first.
    pub nb: &'s [[f64; 5]],
    /// `nb` prepared for the front and the radius ([`FrontArcs::prepare`]).
    pub arcs: &'s FrontArcs,
    pub s: ScanSpec,
}

/// The nearest neighbours whose spheres are first tried for covering every position
/// touching the front ([`FrontArcs::covered_by_first`]): most radii that fail at a
/// buried front are shown to fail by these alone, at a fraction of the full scan's cost
/// (which grows as the square of the neighbours).
const PROOF_NEIGHBOURS: usize = 16;

/// The best candidates found.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Found {
    /// Tangent to three spheres: (squared distance to the seed, contacts, centre, wall
    /// distance bound).
    pub triple: Option<(f64, usize, [f64; 3], f64)>,
    /// Tangent to two spheres and the wall: (squared distance to the seed, centre).
    pub wall: Option<(f64, [f64; 3])>,
    /// Candidates tested.
    pub tried: u64,
}

impl Found {
    /// The best of two scans of disjoint circles, `self`'s on a tie (so that the order
    /// the two were found in does not matter).
    pub fn merge(self, o: Found, contacts: bool) -> Found {
        let wall = match (self.wall, o.wall) {
            (Some(a), Some(b)) => Some(if b.0 < a.0 { b } else { a }),
            (a, b) => a.or(b),
        };
        let triple = match (self.triple, o.triple) {
            (Some(a), Some(b)) => {
                let better = if contacts { b.1 > a.1 || (b.1 == a.1 && b.0 < a.0) } else { b.0 < a.0 };
                Some(if better { b } else { a })
            }
            (a, b) => a.or(b),
        };
        Found { triple, wall, tried: self.tried + o.tried }
    }
}

impl<F: Field<3> + ?Sized> Scan<'_, F> {
    /// Squared distance to the seed (the ranking's key).
    #[inline]
    fn key(&self, p: &[f64; 3]) -> f64 {
        let d = self.s.cell.delta(p, &self.s.seed);
        d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    }

    #[inline]
    fn in_region(&self, p: &[f64; 3]) -> bool {
        self.s.region.is_none_or(|g| g.contains(p))
    }

    /// Scan every circle on this thread (`arcs`: the scratch of one circle). A scan for
    /// the best candidate works on the two halves of the circles ([`Part::half`]) and
    /// merges them, as two threads do ([`super::helper`]): the same result on any number.
    pub fn run(&self, arcs: &mut CircleArcs) -> Found {
        if self.s.any {
            if self.covered(Part::ALL, arcs, &|| false) {
                return Found::default();
            }
            return self.part(Part::ALL, arcs);
        }
        if self.covered(Part::half(0), arcs, &|| false) && self.covered(Part::half(1), arcs, &|| false) {
            return Found::default();
        }
        self.part(Part::half(0), arcs).merge(self.part(Part::half(1), arcs), self.s.contacts)
    }

    /// Whether the nearest neighbours leave no room on the front, shown on the circles of
    /// `part` ([`FrontArcs::covered_by_first_part`]; `false` when there are too few of them
    /// for the proof to pay, or when `stop` says so).
    pub fn covered(&self, part: Part, arcs: &mut CircleArcs, stop: &dyn Fn() -> bool) -> bool {
        self.has_proof() && self.arcs.covered_by_first_part(PROOF_NEIGHBOURS, part, arcs, stop)
    }

    /// Whether the front has neighbours enough for the covering proof to be tried.
    pub fn has_proof(&self) -> bool {
        self.nb.len() > PROOF_NEIGHBOURS
    }

    /// Scan the circles of `part`.
    pub fn part(&self, part: Part, arcs: &mut CircleArcs) -> Found {
        let (nb, r, eps, tol) = (self.nb, self.s.r, self.s.eps, self.s.tol);
        let lip = self.field.lipschitz();
        let mut found = Found::default();
        let mut blocker = 0usize;
        for j in part.of(nb.len()) {
            let sj = &nb[j];
            let Some(k) = self.arcs.circle(j, arcs) else { continue };
            // the circle lies within d_j of c_j: it reaches the wall only if c_j is near it
            if self.s.near_wall && sj[4] - lip * (sj[3] + r) <= r + tol {
                let slack = WALL_GUESS_SLACK * r;
                let bound = found.wall.map_or(f64::INFINITY, |b| b.0.sqrt() + slack);
                let worth = |g: &[f64; 3]| self.key(g).sqrt() < bound && clear_of(nb, g, r - slack, eps, &mut 0);
                let (wall, tried) = (&mut found.wall, &mut found.tried);
                wall_points(self.field, &k, r, tol, worth, |p| {
                    *tried += 1;
                    let kp = self.key(&p);
                    // the search placed it at distance r to r + tol from the wall
                    if wall.is_none_or(|b| kp < b.0) && self.in_region(&p) && clear_of(nb, &p, r, eps, &mut blocker) {
                        *wall = Some((kp, p));
                    }
                });
                if self.s.any && found.wall.is_some() {
                    break;
                }
            }
            if found.wall.is_some() {
                // no candidate tangent to three spheres can win any more
                continue;
            }
            // a candidate tangent to j and an earlier neighbour was met on that neighbour's
            // circle (or that circle is covered, and so is it)
            for ai in 0..arcs.later().len() {
                let arc = arcs.later()[ai];
                let Some(ends) = arc.ends() else { continue };
                let sk = &nb[arc.k];
                for q in ends {
                    found.tried += 1;
                    if !arcs.clear(&q) {
                        continue;
                    }
                    let p = point(&k, &q);
                    let kp = self.key(&p);
                    if !self.s.contacts && found.triple.is_some_and(|b| kp >= b.0) {
                        continue;
                    }
                    // the field is Lipschitz (1 for a distance): a lower bound of the wall
                    // distance from each of the three spheres the candidate touches
                    let lower = (self.s.w0 - lip * self.s.d0).max(wall_bound(sj, r, lip)).max(wall_bound(sk, r, lip));
                    // the arcs agree with the overlap test; it confirms the candidate in space
                    if !(self.in_region(&p)
                        && clear_of(nb, &p, r, eps, &mut blocker)
                        && (lower >= r + eps || inside(self.field, &p, r, eps)))
                    {
                        continue;
                    }
                    let n = if self.s.contacts { touching(nb, &p, r) } else { 0 };
                    if found.triple.is_none_or(|b| n > b.1 || (n == b.1 && kp < b.0)) {
                        found.triple = Some((kp, n, p, lower));
                        if self.s.any {
                            return found;
                        }
                    }
                }
            }
        }
        found
    }
}

/// A lower bound of the wall distance at a centre `s[3] + r` from sphere `s` (its wall
/// distance in `s[4]`), for a field of Lipschitz constant `lip`.
fn wall_bound(s: &[f64; 5], r: f64, lip: f64) -> f64 {
    if lip == 1.0 {
        s[4] - s[3] - r
    } else {
        s[4] - lip * (s[3] + r)
    }
}
